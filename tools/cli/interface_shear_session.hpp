// An interface shear run driven phase by phase from outside the command line (the Python
// InterfaceShear): the run, files and results of `interphase run`, with the shear stopped and
// continued where the caller says and a hook at every row of series.csv.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "interphase/core/engine/any_world.hpp"
#include "interphase/core/scene/interface_shear.hpp"
#include "interphase/core/scene/scene_spec.hpp"
#include "run_scene.hpp"

namespace interphase::cli {

/// An interrupted preparation (InterfaceShearSession::prepare).
struct PreparationInterrupted : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class InterfaceShearSession {
 public:
  virtual ~InterfaceShearSession() = default;

  /// Prepares the sample and writes the start of shearing (snapshots/start.csv and its
  /// companions, surface.csv, a checkpoint). `interrupted()` is asked every few thousand
  /// steps; true ends the preparation with PreparationInterrupted, and the sample is lost
  /// (a later prepare() is an InputError). InputError if it is prepared already.
  virtual void prepare(const std::function<bool()>& interrupted) = 0;
  [[nodiscard]] virtual bool prepared() const noexcept = 0;
  /// Shears on to `until` m of shear (nullopt: the scene's end), calling on_row(row) after
  /// each row of series.csv; on_row returning true stops there (at the last row it is too late:
  /// the run finishes). A stop short of the end
  /// writes series.csv, columns.csv and a checkpoint (`interphase run --resume` finishes it)
  /// and returns false; the end finishes the run as `interphase run` does (final snapshot,
  /// summary.json, bands, figures) and returns true. InputError before prepare() or after the
  /// end; InstabilityError as the command line's.
  virtual bool shear(std::optional<double> until, const std::function<bool(const scene::ShearState&)>& on_row) = 0;
  [[nodiscard]] virtual double shear_displacement() const = 0;
  [[nodiscard]] virtual bool finished() const noexcept = 0;
  /// series.csv as it stands.
  [[nodiscard]] virtual const std::string& series_csv() const noexcept = 0;
  /// summary.json: the finished run's, or the run's so far.
  [[nodiscard]] virtual std::string summary_json() const = 0;
  /// The test's world: its particles in id order, contacts and walls.
  [[nodiscard]] virtual AnyWorld& world() noexcept = 0;
};

/// The session of `spec`'s interface shear test, writing into options.out_dir. Sets the
/// OpenMP thread count from options.threads. InputError for a test that cannot be built.
std::unique_ptr<InterfaceShearSession> open_interface_shear(const scene::SceneSpec& spec, const RunOptions& options);

}  // namespace interphase::cli
