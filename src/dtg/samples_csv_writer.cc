#include "dtg/samples_csv_writer.h"

#include <sstream>

#include "dtg/text_number.h"

namespace dtg {

namespace {

constexpr std::size_t kPieceBytes = 1 << 20;

}  // namespace

SamplesCsvWriter::SamplesCsvWriter(Sink sink, const std::string& comment) : sink_(std::move(sink)) {
  if (!comment.empty()) {
    std::istringstream c(comment);
    for (std::string l; std::getline(c, l);) pending_ += "# " + l + "\n";
  }
  pending_ += "start,position,t_s,Jx_mA,Jy_mA\n";
}

void SamplesCsvWriter::Row(const std::string& start, const std::string& position, double t_s,
                           double Jx_mA, double Jy_mA) {
  pending_ += start;
  pending_ += ',';
  pending_ += position;
  pending_ += ',';
  pending_ += FormatDouble(t_s);
  pending_ += ',';
  pending_ += FormatDouble(Jx_mA);
  pending_ += ',';
  pending_ += FormatDouble(Jy_mA);
  pending_ += '\n';
  if (pending_.size() >= kPieceBytes) Drain();
}

void SamplesCsvWriter::Block(const SampleBlock& b) {
  for (std::size_t i = 0; i < b.t_s.size(); ++i)
    Row(b.start, b.position, b.t_s[i], b.Jx_mA[i], b.Jy_mA[i]);
}

void SamplesCsvWriter::Finish() { Drain(); }

void SamplesCsvWriter::Drain() {
  if (pending_.empty()) return;
  sink_(pending_);
  pending_.clear();
}

}  // namespace dtg
