#include "dtg/app/buffer_upload.h"

#include "dtg/app/output_paths.h"
#include "dtg/error.h"
#include "dtg/hw/archive/pg_db.h"

namespace dtg::app {

void BufferUploadRequest::Validate() const {
  RequireField("buffer", !buffer.empty());
  if (!archive.empty() && !hw::IsServerLocation(archive))
    ThrowBadField("request.archive",
                  RequestField("archive") + " '" + Excerpt(archive) +
                      "' is not a postgresql:// URI: a buffer is kept for a server's archive only",
                  {"archive", archive, "postgresql://...", "", {}});
}

BufferUploadOutcome UploadSessionBuffer(const BufferUploadRequest& r) {
  r.Validate();
  const std::optional<hw::BufferContents> contents = hw::ReadBuffer(r.buffer);
  if (!contents)
    ThrowBadField("request.buffer", RequestField("buffer") + " " + r.buffer + ": no such file",
                  {"buffer", r.buffer, "", "", {}});
  BufferUploadOutcome out;
  const std::string location = r.archive.empty() ? contents->archive : r.archive;
  hw::Archive archive(location, hw::OpenMode::kReadWrite);
  out.archive = archive.db().path();
  const std::optional<hw::SessionRecord> session = archive.FindSession(contents->session_name);
  if (!session)
    ThrowBadInput("archive.no-session", out.archive + ": no session '" + contents->session_name +
                                            "' (the buffer " + r.buffer + " is of " +
                                            contents->archive + ")");
  // The claim first: a buffer whose run still measures (its process alive) is refused.
  archive.ClaimSession(session->id);
  out.report = hw::UploadBuffer(archive, *session, r.buffer);
  out.session = session->name;
  out.state = archive.FindSession(session->name)->state;
  return out;
}

}  // namespace dtg::app
