// dtgcal.run_study / merge_studies: the study workflows (dtg/app/study.h), `dtgcal study run` and
// `study merge`: the trials as a dict of numpy columns (trials.csv) and the dtg-study-summary/1
// summary, computed from the same CSV text as the command's, so that both give the same
// numbers. The requests' fields are the keywords.
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "dtg/app/study.h"
#include "keywords.h"

namespace py = pybind11;

namespace dtg::python {

namespace {

Keywords RunKeywords(app::StudyRunRequest* r) {
  Keywords k;
  k.Integer("shard_k", &r->shard_k)
      .Integer("shard_n", &r->shard_n)
      .Integer("threads", &r->threads)
      .Flag("sigmas", &r->sigmas)
      .Flag("plots", &r->plots);
  return k;
}

Keywords MergeKeywords(app::StudyMergeRequest* r) {
  Keywords k;
  k.Flag("plots", &r->plots);
  return k;
}

py::dict RunStudy(const py::object& study, const py::object& out, const py::kwargs& kwargs) {
  app::StudyRunRequest r;
  r.plots = false;  // Python's default: no gnuplot unless asked
  RunKeywords(&r).Apply(kwargs);
  r.study = OptionalPath(study, "study");
  r.out = OptionalPath(out, "out");
  app::StudyRunOutcome outcome;
  {
    py::gil_scoped_release release;  // trials run on TBB's threads
    outcome = app::RunStudy(r);
  }
  py::dict result;
  result["trials"] = CsvColumns(outcome.csv);
  result["summary"] = ToPython(nlohmann::ordered_json::parse(outcome.summary));
  return result;
}

void MergeStudies(const std::vector<std::string>& dirs, const py::object& out,
                  const py::kwargs& kwargs) {
  app::StudyMergeRequest r;
  r.plots = false;
  MergeKeywords(&r).Apply(kwargs);
  r.dirs = dirs;
  r.out = OptionalPath(out, "out");
  py::gil_scoped_release release;
  app::MergeStudies(r);
}

}  // namespace

void BindStudy(py::module_& m) {
  app::StudyRunRequest run;
  app::StudyMergeRequest merge;
  const std::string run_doc =
      "dtgcal study run: a sensitivity study (dtg-study/1 file), or its shard_k-th of shard_n "
      "blocks of trials. Returns {'trials': dict of numpy columns as trials.csv, 'summary': "
      "the dtg-study-summary/1 dict}; with out, also writes the output directory (plots "
      "through gnuplot when plots=True). Keywords: " +
      RunKeywords(&run).Names() + ".";
  m.def("run_study", &RunStudy, py::arg("study"), py::arg("out") = py::none(), run_doc.c_str());
  const std::string merge_doc =
      "dtgcal study merge: merges shard directories of one study into out. Keywords: " +
      MergeKeywords(&merge).Names() + ".";
  m.def("merge_studies", &MergeStudies, py::arg("dirs"), py::arg("out"), merge_doc.c_str());
}

}  // namespace dtg::python
