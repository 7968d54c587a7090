// jemalloc's built-in options for the executables that link it (cmake/Allocator.cmake): its
// extents are advised as transparent huge pages ("thp:always": madvise(MADV_HUGEPAGE), which the
// kernel honours in its default "madvise" mode), and so is its metadata once it grows. A
// MALLOC_CONF in the environment still overrides them.
extern "C" {
// NOLINTNEXTLINE: the name and type are jemalloc's interface.
const char* malloc_conf = "thp:always,metadata_thp:auto";
}
