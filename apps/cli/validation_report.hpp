#pragma once
/// What `framesim validate` measured and how it is written: validation.json, tables, the centre-line samples
/// (centreline.csv) and the error fields (error_slice.png, error.vti). The line plots are drawn from these files
/// by the Python module framesim.plot (python/framesim/plot.py), so the C++ side needs no plotting.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "framesim/model/precomputation.hpp"
#include "framesim/scenefile/scene.hpp"
#include "framesim/simulation/simulation.hpp"
#include "framesim/validation/model_comparison.hpp"
#include "validate_command.hpp"

namespace framesim::cli {

/// One simulated model of the validation: its scene (with overrides), precomputation, simulation and costs.
struct ModelRun {
  std::string label;                  ///< "FEM", or the swept values ("frames.count=20")
  std::vector<std::string> overrides; ///< the --set values it was built with
  std::string series;                 ///< --series value ("" without)
  std::string sweep;                  ///< --sweep value ("" without)
  std::unique_ptr<scenefile::Scene> scene;
  std::unique_ptr<model::Precomputation> pre;
  std::unique_ptr<simulation::Simulation> simulation;
  double precompute_seconds = 0.0; ///< scene parsing + material + frames + shape functions
  double build_seconds = 0.0;      ///< samples / mesh, energy terms, constraints
  double solve_seconds = 0.0;      ///< all steps
  int steps = 0;                   ///< steps completed
  int newton_iterations = 0;
  bool ok = false;
  std::string failure; ///< the failed step's report when !ok
};

/// Collects the FEM, every coarser FEM and every frame run, compares each with the FEM, and writes the report files.
class ValidationReport {
public:
  ValidationReport(const ValidateArguments& arguments, ModelRun fem);

  /// Compares `run` with the FEM (when it succeeded) and keeps the numbers; releases the run's simulation.
  void add(ModelRun run);

  /// Compares the coarser FEM `run` (a --fem-coarse value: `label`, and `overrides` its own KEY=VALUE) with the FEM
  /// on the FEM's voxel centres (validation::compare_models_across_grids) when it succeeded, and keeps the numbers;
  /// releases the run's simulation. Throws InputError when the FEM's voxels are not covered by the coarse FEM's
  /// object.
  void add_fem_resolution(ModelRun run, std::string label, std::vector<std::string> overrides);

  /// Writes validation.json, table.md, table.csv, centreline.csv, error_slice.png, error.vti and, with coarse
  /// FEMs, fem_resolutions.csv into `directory` (created). Without a compared run (the FEM or every frame run
  /// failed) only validation.json and the tables.
  void write(const std::filesystem::path& directory, double wall_seconds) const;

  /// The validation was stopped by `signal` (SIGINT, SIGTERM) during `during` (a run's label): validation.json
  /// says so ("result": "interrupted"), and holds the runs completed before it.
  void set_interrupted(int signal, std::string during);

private:
  struct Row {
    std::string label, series, sweep;
    std::vector<std::string> overrides;
    bool ok = false;
    std::string failure;
    std::size_t frames = 0, samples = 0, integration_points = 0;
    long dofs = 0, free_dofs = 0;
    int steps = 0, newton_iterations = 0;
    double precompute_seconds = 0.0, build_seconds = 0.0, solve_seconds = 0.0;
    std::string frame_type, shape_functions, sample_mode;
    std::optional<validation::ModelComparison> comparison;
  };
  /// A coarser FEM (--fem-coarse) against the FEM.
  struct FemRow {
    std::string label;
    std::vector<std::string> overrides;
    bool ok = false;
    std::string failure;
    Eigen::Vector3d voxel_size = Eigen::Vector3d::Zero(); ///< metres
    int subdivision = 1;
    std::string model = "fem"; ///< scenefile::model_kind_name
    int coarsening = 1;        ///< composite FEM: voxels per brick edge
    bool condensation = false; ///< composite FEM: condensed bricks
    std::size_t elements = 0, nodes = 0, integration_points = 0;
    long dofs = 0, free_dofs = 0;
    int steps = 0, newton_iterations = 0;
    double precompute_seconds = 0.0, build_seconds = 0.0, solve_seconds = 0.0;
    std::optional<validation::ModelComparison> comparison;
  };
  /// The inside voxels on the line through the object's centre along its longest extent, in order along it.
  struct CentreLine {
    std::vector<std::int64_t> voxels; ///< linear voxel indices; empty without a compared run
    int axis = 0;                     ///< the line's direction (0, 1, 2: x, y, z)
    int component = 2;                ///< the displacement component largest along it in the FEM
    std::vector<std::size_t> slots;   ///< voxel index → position in the comparisons' voxel lists
  };
  /// The last run compared with the FEM, or nullptr (the error fields show it).
  [[nodiscard]] const Row* last_compared() const;
  [[nodiscard]] CentreLine centre_line() const;
  [[nodiscard]] nlohmann::json json(double wall_seconds, const CentreLine& line) const;
  void write_tables(const std::filesystem::path& directory) const;
  /// centreline.csv: run,x,y,z,u_x,u_y,u_z (metres) for the FEM ("fem") and every compared run (its index in
  /// validation.json's "runs"), one row per voxel centre of `line`.
  void write_centre_line(const std::filesystem::path& directory, const CentreLine& line) const;
  /// error_slice.png (the last compared run's error on the middle slice) and error.vti.
  void write_error_fields(const std::filesystem::path& directory) const;

  const ValidateArguments* m_arguments;
  ModelRun m_fem;
  std::vector<Row> m_rows;
  std::vector<FemRow> m_fem_rows;
  int m_interrupt_signal = 0; ///< 0: not interrupted
  std::string m_interrupted_during;
};

} // namespace framesim::cli
