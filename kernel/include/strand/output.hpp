// One folder per run: config.toml, run.json, diagnostics.csv, snapshots/ (.vtp per output
// time, collected by snapshots.pvd for ParaView, and .csv).
//
// config.toml, run.json and each snapshot's .vtp and .csv are written to a temporary name and
// renamed, so a reader never sees a half-written file. diagnostics.csv and snapshots.pvd grow by
// one entry per output at O(1) cost: a diagnostics row is appended in one write; the new
// DataSet line of the .pvd is written over its closing tags, which are written again after it,
// so the .pvd is a complete XML document after every output.
//
// Snapshot formats (one snapshot may hold several named curves):
//   snap_NNNNNN.vtp  ASCII VTK XML PolyData, one polyline per curve (a closed curve repeats its
//                    first point). FieldData: TimeValue (Float64, 1), curve_name (String, one per
//                    curve, VTK's ASCII string encoding: character codes, each name ended by 0).
//                    PointData: curve (Int32 id), the scalar point data (Float64) and the vector
//                    point data (Float64, NumberOfComponents="3"). CellData (one value per
//                    polyline): curve (Int32 id), closed (UInt8 0/1). An XML comment lists
//                    "curve <id> <name>: <n> points, closed|open" for a human reader.
//   snap_NNNNNN.csv  numeric only: curve,x,y,z,<scalars...>,<v>_x,<v>_y,<v>_z,...,t  (one row per
//                    point; curve is the id of the .vtp's curve_name; t the snapshot time).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "strand/api.hpp"
#include "strand/model.hpp"

namespace strand {

// Writes a hidden temporary file beside path (".<name>.tmp<pid>") and renames it to path.
STRAND_API void write_atomically(const std::filesystem::path& path, const std::string& content);

// Makes dir ready for a new run of `model` whose resolved config has config_hash: an output
// folder holds one run. When dir holds a run's files (config.toml, run.json, diagnostics.csv,
// checkpoint.bin, snapshots.pvd, snapshots/snap_*, figures/) they are removed if its checkpoint
// names the same model and config hash (the computation re-done, e.g. to another t_end) or if
// overwrite is set; otherwise (another model, another config, no readable checkpoint) it is an
// InputError. Other files are left alone. A path that exists and is not a folder is an InputError.
STRAND_API void prepare_run_folder(const std::filesystem::path& dir, const std::string& model,
                                   std::uint64_t config_hash, bool overwrite);

// Checks a snapshot's curves: at least one point each, every curve with the same point-data
// and vector-data names in the same order, as many values (columns) as the curve has points,
// names usable as CSV columns and distinct from curve, x, y, z, t and each other. Throws
// std::logic_error naming the curve and the array (a model bug).
STRAND_API void validate_snapshot(const std::vector<CurveGeometry>& curves);

class STRAND_API OutputFolder {
 public:
  // Creates dir (and snapshots/) and removes the temporary files a killed writer left; a path
  // that is not a folder, or one that cannot be created, is an InputError.
  explicit OutputFolder(std::filesystem::path dir);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& dir() const { return dir_; }

  void write_config(const std::string& toml);
  void write_run_json(const std::string& json);
  // The diagnostics columns after t. Writes diagnostics.csv with the header only, truncating
  // an old one; when an old diagnostics.csv exists it is kept until the first row (or resume(),
  // which may follow, and then keeps its rows up to the restart time).
  void set_diagnostic_names(std::vector<std::string> names);
  // Appends one row (one write of the whole line). Throws std::logic_error when the number of
  // values differs from the number of names.
  void add_diagnostics(double t, const std::vector<double>& values);
  // Writes snapshots/snap_NNNNNN.{vtp,csv} (validate_snapshot first) and appends it to
  // snapshots.pvd.
  void write_snapshot(double t, const std::vector<CurveGeometry>& curves);
  // Continues the folder of a run restarted at time t: keeps diagnostics rows and snapshots up
  // to t (those after it belong to the part of the run that is being redone: their rows, a
  // row cut by a kill, their .pvd entries and files go), rewriting diagnostics.csv and
  // snapshots.pvd once; snapshot numbering continues after the last kept.
  void resume(double t);

 private:
  void start_diagnostics(const std::string& content);
  void start_pvd(const std::string& datasets);

  std::filesystem::path dir_;
  std::vector<std::string> names_;
  bool names_set_ = false;
  bool header_pending_ = false;  // diagnostics.csv still holds an old run's rows
  bool resumed_ = false;
  int diag_fd_ = -1;           // diagnostics.csv, opened for appending
  int pvd_fd_ = -1;            // snapshots.pvd, written at pvd_tail_
  std::int64_t pvd_tail_ = 0;  // offset of the closing tags in snapshots.pvd
  std::size_t next_snapshot_ = 0;
};

}  // namespace strand
