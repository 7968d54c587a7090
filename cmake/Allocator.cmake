# DTG_JEMALLOC: the dtgcal executable and the benchmarks allocate with jemalloc (Debian's
# libjemalloc-dev, its static PIC archive), configured for transparent huge pages
# (src/allocator/jemalloc_conf.cc). Why: a fit over thousands of gyros touches hundreds of MB
# for the first time, and on this class of VM each 4 KiB page fault costs 10-25 us; with glibc's
# malloc (which only madvises huge pages under GLIBC_TUNABLES=glibc.malloc.hugetlb=1, read at
# start-up, so a process cannot set it for itself) 10,000 gyros take 3.3 s, with jemalloc's huge
# pages 1.9-2.4 s on 2 threads (docs/benchmarks.md). Libraries and the Python module keep the host's malloc:
# an allocator is the executable's choice. Off under the sanitizers and the fuzzers, which bring
# their own allocator.
include_guard(GLOBAL)

add_library(dtg_allocator INTERFACE)
set(_dtg_jemalloc_default ON)
if(DTG_SANITIZE OR DTG_FUZZ OR DTG_TSAN)
  set(_dtg_jemalloc_default OFF)
endif()
option(DTG_JEMALLOC "Link jemalloc (with transparent huge pages) into dtgcal and the benchmarks"
       ${_dtg_jemalloc_default})
if(NOT DTG_JEMALLOC)
  return()
endif()
find_library(DTG_JEMALLOC_ARCHIVE NAMES libjemalloc_pic.a PATHS /usr/lib/x86_64-linux-gnu /usr/lib)
if(NOT DTG_JEMALLOC_ARCHIVE)
  message(STATUS "dtgcal: libjemalloc_pic.a not found (libjemalloc-dev): glibc's malloc")
  return()
endif()
target_sources(dtg_allocator INTERFACE ${CMAKE_SOURCE_DIR}/src/allocator/jemalloc_conf.cc)
# Threads::Threads: found by the top-level CMakeLists.txt.
target_link_libraries(dtg_allocator INTERFACE ${DTG_JEMALLOC_ARCHIVE} Threads::Threads ${CMAKE_DL_LIBS})
