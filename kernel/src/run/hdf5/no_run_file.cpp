// A build without HDF5: RunSettings refuses [output] format = "hdf5" and "both" (has_hdf5()),
// so OutputFolder never reaches these.
#include <stdexcept>

#include "../run_file.hpp"

namespace strand {

struct RunFile::Impl {};

namespace {
[[noreturn]] void no_hdf5() { throw std::logic_error("run.h5: this build has no HDF5"); }
}  // namespace

std::unique_ptr<RunFile> RunFile::create(const std::filesystem::path&, const RunInfo&,
                                         const std::vector<std::string>&, const RunFileText&) {
  no_hdf5();
}
std::unique_ptr<RunFile> RunFile::open(const std::filesystem::path&) { no_hdf5(); }
RunFile::~RunFile() = default;
std::vector<std::string> RunFile::diagnostic_names() const { no_hdf5(); }
void RunFile::add_diagnostics(double, const std::vector<double>&) { no_hdf5(); }
void RunFile::add_snapshot(std::size_t, double, const std::vector<CurveGeometry>&) { no_hdf5(); }
std::size_t RunFile::cut(double) { no_hdf5(); }

bool has_hdf5() { return false; }

}  // namespace strand
