// One folder per run: config.toml, run.json, diagnostics.csv, and the snapshots: with format vtp
// (the default) snapshots/ (.vtp per output time, collected by snapshots.pvd for ParaView, and
// with [output] csv a .csv twin), with hdf5 run.h5 (every snapshot and diagnostics row in one file), with both all of
// them.
//
// config.toml, run.json and each snapshot's .vtp and .csv are written to a temporary name and
// renamed, so a reader never sees a half-written file. diagnostics.csv and snapshots.pvd grow by
// one entry per output at O(1) cost: a diagnostics row is appended in one write; the new
// DataSet line of the .pvd is written over its closing tags, which are written again after it,
// so the .pvd is a complete XML document after every output.
//
// Snapshot formats (one snapshot may hold several named curves):
//   snap_NNNNNN.vtp  VTK XML PolyData (version 1.0, header_type UInt64), one polyline per curve
//                    (a closed curve repeats its first point). FieldData is ASCII; PointData,
//                    CellData, Points and Lines are in one raw <AppendedData> block, each array
//                    zlib-compressed (compressor vtkZLibDataCompressor: UInt64 header of block
//                    count, block size, last block size, compressed sizes; 32 KiB blocks), the
//                    values little-endian, as in memory (bit for bit). FieldData: TimeValue (Float64, 1), curve_name
//                    (String, one per curve, VTK's ASCII string encoding: character codes, each name ended by 0), the
//                    run's metadata: model, scheme, strand_version, commit (String, 1), N (Int32, 1), dt (Float64, 1:
//                    the fixed step, or an adaptive run's first). PointData: curve (Int32 id), the scalar point data
//                    (Float64) and the vector point data (Float32, NumberOfComponents="3": frames and
//                    velocities, for drawing; every form holds them rounded to single precision). CellData (one value
//                    per polyline): curve (Int32 id), closed (UInt8 0/1). An XML comment lists "curve <id> <name>: <n>
//                    points, closed|open" for a human reader.
//   snap_NNNNNN.csv  (with [output] csv) '#' lines first: "# strand <version> commit <commit> model=<m> N=<N>
//                    scheme=<s> dt=<dt> adaptive=<true|false> t=<t>", then one "# curve <id>
//                    closed|open name=<name>" per curve; then the header
//                    curve,x,y,z,<scalars...>,<v>_x,<v>_y,<v>_z,...,t and one numeric row per point
//                    (curve is the id of the curve lines and of the .vtp's curve_name; t the time).
//   run.h5           HDF5 in netCDF-4's conventions (dimensions are dimension scales, so
//                    xarray.open_dataset(path, engine="h5netcdf") gives labelled arrays). The
//                    root: the snapshots over the dimensions time (coordinate: their times),
//                    point (0 .. P-1, every curve's points one after the other) and component
//                    (x, y, z); position (time, point, component), each point-data array (time,
//                    point), each vector (time, point, component), float64; curve (point, int32,
//                    a coordinate) and index (time, int64: the NNNNNN of the .vtp). Root
//                    attributes: strand_version, commit, model, scheme, title, config (the
//                    resolved config.toml), N (int64), dt (float64), adaptive (int64 0/1), every
//                    number of the config's tables as "section.key" (model.gamma, ...), columns
//                    (curve, position, the point data, the vectors), curve_names, curve_closed
//                    (uint8). Group /diagnostics: one float64 variable per diagnostics column
//                    over its own dimension time (the rows' times), with long_name and units
//                    from the model's declared diagnostics; attribute columns (t, ...). Flushed
//                    (H5Fflush) after every row and snapshot; see OutputFolder.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "strand/api.hpp"
#include "strand/plugin/model.hpp"

namespace strand {

enum class OutputFormat { vtp, hdf5, both };

// What every snapshot says about the run that wrote it (besides the kernel's version and commit).
struct RunInfo {
  std::string model;
  int n = 0;
  std::string scheme;
  double dt = 0.0;  // time.dt: the fixed step, or an adaptive run's first step
  bool adaptive = false;
};

struct RunResult;  // strand/run/simulation.hpp
class RunFile;     // run.h5 (kernel/src/run/run_file.hpp)

// Writes a hidden temporary file beside path (".<name>.tmp<pid>") and renames it to path.
STRAND_API void write_atomically(const std::filesystem::path& path, const std::string& content);

// Holds an output folder for one run at a time: an flock on dir/.strand.lock (which holds the
// holder's PID), taken before anything is written and released when this is destroyed or the
// process ends, so the lock of a killed holder is simply taken over. Creates dir. A folder that
// another run (a runner, a sweep point, a Python checkpoint()) holds is an InputError naming its
// PID; so is a path that exists and is not a folder, or a symbolic link to nothing.
class STRAND_API FolderLock {
 public:
  explicit FolderLock(const std::filesystem::path& dir);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_ = -1;
};

// The files of the run a folder held, moved aside (into dir/.strand-previous) by
// prepare_run_folder: put back when this is destroyed, unless discard() was called first (once
// the new run has written its first checkpoint). A run that fails before then, or is killed
// (the next prepare_run_folder puts them back), leaves the old run as it was.
class STRAND_API PreviousRun {
 public:
  PreviousRun() = default;
  explicit PreviousRun(std::filesystem::path dir) : dir_(std::move(dir)) {}
  PreviousRun(PreviousRun&& o) noexcept : dir_(std::exchange(o.dir_, {})) {}
  PreviousRun& operator=(PreviousRun&&) = delete;
  ~PreviousRun();
  void discard();

 private:
  std::filesystem::path dir_;  // empty: nothing set aside
};

// Makes dir ready for a new run of `model` whose resolved config has config_hash: an output
// folder holds one run. When dir holds a run's files (config.toml, run.json, diagnostics.csv,
// checkpoint.bin, snapshots.pvd, run.h5, snapshots/snap_*, figures/) they are moved aside if its
// checkpoint names the same model and config hash (the computation re-done, e.g. to another
// t_end), if it has no checkpoint.bin (a run killed or failed before its first one holds no
// run) or if overwrite is set; otherwise (another model, another config, an unreadable
// checkpoint) it is an InputError. Other files are left alone. Files an earlier call set aside
// and never discarded (that run was killed) are put back first. Call it holding the FolderLock.
[[nodiscard]] STRAND_API PreviousRun prepare_run_folder(const std::filesystem::path& dir, const std::string& model,
                                                        std::uint64_t config_hash, bool overwrite);

// Checks a snapshot's curves: at least one point each, every curve with the same point-data
// and vector-data names in the same order, as many values (columns) as the curve has points,
// names usable as CSV columns and distinct from curve, x, y, z, t and each other. Throws
// std::logic_error naming the curve and the array (a model bug).
STRAND_API void validate_snapshot(const std::vector<CurveGeometry>& curves);

struct Checkpoint;

// The snapshot files (.vtp, .csv, the .pvd entry) and checkpoint.bin are formatted, compressed
// and written by one writer thread, in the order they were asked for, while the caller computes
// on: the same bytes, in the same order, as written in line (a killed run leaves the same
// prefix of that sequence). Diagnostics rows, config.toml, run.json and run.h5 are written by
// the caller; run.json and resume() wait for the writer first. A write that fails stops the
// writer (what was asked after it is not written) and its error is thrown by the next call
// that hands the writer work, by flush() and by write_run_json().
class STRAND_API OutputFolder {
 public:
  // Creates dir (and snapshots/) and removes the temporary files a killed writer left; a path
  // that is not a folder, or one that cannot be created, is an InputError. A format other than
  // vtp needs a build with HDF5 (has_hdf5(); RunSettings refuses it otherwise).
  //
  // run.h5 is created through a temporary name (complete or absent), then kept open and flushed
  // after every diagnostics row and snapshot: a run killed between two writes leaves it readable
  // with everything written up to the kill. HDF5 has no journal: a kill during a write or flush
  // can leave it unreadable, and then only the vtp files (format both) keep the run's history.
  // HDF5 locks the file while the run writes it: read it when the run has ended.
  // csv: a snap_NNNNNN.csv twin beside each .vtp ([output] csv).
  explicit OutputFolder(std::filesystem::path dir, OutputFormat format = OutputFormat::vtp, bool csv = false);
  ~OutputFolder();  // waits for the writer; a write error not yet thrown is dropped
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }

  // The run's metadata, written into every snapshot (and run.h5): before the first snapshot.
  void set_run_info(RunInfo info);
  void write_config(const std::string& toml);
  // run.json, a JSON object: strand_version, commit, model, config (config_source: the file,
  // "(default)", ...; RunRequest::source), status (completed, blew_up, failed or interrupted),
  // message, t_reached, steps, rejected_steps, rhs_evaluations, N, dt, adaptive and scheme
  // (set_run_info's), invariant_drift (name -> largest drift) and wall_seconds.
  void write_run_json(const std::string& config_source, const RunResult& result);
  // The diagnostics columns after t. Writes diagnostics.csv with the header only, truncating
  // an old one; when an old diagnostics.csv exists it is kept until the first row (or resume(),
  // which may follow, and then keeps its rows up to the restart time).
  void set_diagnostic_names(std::vector<std::string> names);
  // The same from the model's declared columns, whose meanings and units run.h5 records
  // (long_name, units).
  void set_diagnostic_columns(const std::vector<Diagnostic>& columns);
  // Appends one row (one write of the whole line). Throws std::logic_error when the number of
  // values differs from the number of names.
  void add_diagnostics(double t, const std::vector<double>& values);
  // Writes snapshots/snap_NNNNNN.{vtp,csv} (validate_snapshot first) and appends it to
  // snapshots.pvd, and/or appends it to run.h5. Every snapshot of a run has the same curves,
  // point counts and arrays (a std::logic_error otherwise, with run.h5).
  void write_snapshot(double t, const std::vector<CurveGeometry>& curves);
  // checkpoint.bin (write_checkpoint's bytes for model), after every snapshot asked for before.
  void write_checkpoint(const std::string& model, const Checkpoint& c);
  // Waits until every snapshot and checkpoint asked for is on disk; throws a write's error.
  void flush();
  // Continues the folder of a run restarted at time t: keeps diagnostics rows and snapshots up
  // to t (those after it belong to the part of the run that is being redone: their rows, a
  // row cut by a kill, their .pvd entries and files go), rewriting diagnostics.csv and
  // snapshots.pvd once; snapshot numbering continues after the last kept. run.h5 is cut back
  // to t the same way; one that is missing or unreadable is a std::runtime_error.
  void resume(double t);

 private:
  void submit(std::function<void()> job);  // to the writer thread, started at the first job
  void start_diagnostics(const std::string& content);
  void start_pvd(const std::string& datasets);
  void resume_snapshots(double t);  // snapshots.pvd and snapshots/ cut back to t
  bool writes_vtp() const { return format_ != OutputFormat::hdf5; }
  bool writes_hdf5() const { return format_ != OutputFormat::vtp; }
  RunFile& run_file();  // run.h5, created at the first write unless resume() opened it

  std::filesystem::path dir_;
  OutputFormat format_;
  bool csv_ = false;
  RunInfo info_;
  bool info_set_ = false;
  std::unique_ptr<RunFile> h5_;
  std::vector<std::string> names_;
  std::vector<std::string> long_names_, units_;  // per name, when set from the declared columns
  std::string config_toml_;                      // write_config's, for run.h5
  bool names_set_ = false;
  bool header_pending_ = false;  // diagnostics.csv still holds an old run's rows
  bool resumed_ = false;
  int diag_fd_ = -1;           // diagnostics.csv, opened for appending
  int pvd_fd_ = -1;            // snapshots.pvd, written at pvd_tail_
  std::int64_t pvd_tail_ = 0;  // offset of the closing tags in snapshots.pvd
  std::size_t next_snapshot_ = 0;
  class Writer;
  std::unique_ptr<Writer> writer_;  // last: joined before the members its jobs use go
};

}  // namespace strand
