// Runs an interface shear test ([interface_shear]): prepares the sample, shears it, and writes
// summary.json, series.csv, columns.csv, surface.csv and snapshots (each file written whole or
// not at all), checkpoints to resume from, and the figures.
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include "band_outputs.hpp"
#include "figures.hpp"
#include "interface_shear_session.hpp"
#include "interphase/core/analysis/band_study.hpp"
#include "interphase/core/analysis/stress_peak.hpp"
#include "interphase/core/engine/state_archive.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/atomic_file.hpp"
#include "interphase/core/io/contacts_csv.hpp"
#include "interphase/core/io/fields_writer.hpp"
#include "interphase/core/io/paraview.hpp"
#include "interphase/core/io/snapshot.hpp"
#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/core/scene/interface_shear.hpp"
#include "interphase/core/scene/run_monitor.hpp"
#include "interphase/core/version.hpp"
#include "progress.hpp"
#include "run_layout.hpp"
#include "run_scene.hpp"
#include "run_status.hpp"
#include "scene_loader.hpp"
#include "stop_request.hpp"

namespace interphase::cli {

namespace {

namespace fs = std::filesystem;
using io::append_number;
using scene::InterfaceShearSpec;
using scene::InterfaceShearTest;
using scene::ShearState;

constexpr const char* series_header =
    "step,time_s,shear_displacement_mm,normal_stress_kpa,shear_stress_kpa,surface_normal_stress_kpa,stress_ratio,"
    "dilation_mm,top_wall_y_mm,kinetic_energy_j,unbalanced_force_ratio,coordination_number,inertial_number,"
    "interior_stress_ratio\n";
constexpr const char* columns_header = "snapshot_mm,column,id,x0_mm,y0_mm,x_mm,y_mm,ux_mm,uy_mm\n";
constexpr const char* checkpoint_name = "checkpoint.bin";
/// Raise whenever what a checkpoint holds changes: an older checkpoint is then refused by name
/// instead of being misread.
constexpr const char* checkpoint_format = "interface shear checkpoint, layout 12";
constexpr int exit_interrupted = 130;

void append_row(std::string& out, const ShearState& s) {
  append_number(out, s.step);
  for (const double v :
       {s.time, 1e3 * s.shear_displacement, 1e-3 * s.normal_stress, 1e-3 * s.shear_stress,
        1e-3 * s.surface_normal_stress, s.stress_ratio, 1e3 * s.dilation, 1e3 * s.top_wall_y, s.kinetic_energy,
        s.unbalanced_force_ratio, s.coordination_number, s.inertial_number, s.interior_stress_ratio}) {
    out += ',';
    append_number(out, v);
  }
  out += '\n';
}

/// FNV-1a of a file's bytes: a resumed run checks that its scene file has not changed.
std::uint64_t file_fingerprint(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot read the scene file");
  std::uint64_t h = 14695981039346656037ull;
  char c;
  while (in.get(c)) h = (h ^ static_cast<unsigned char>(c)) * 1099511628211ull;
  return h;
}

/// The checkpoint's header: format, scene file, its overrides and fingerprint.
void write_checkpoint_header(StateWriter& w, const RunOptions& options) {
  w.expect("interphase checkpoint", checkpoint_format);
  std::string scene = fs::absolute(options.scene_file).string();
  w(scene);
  std::uint64_t n = options.overrides.size();
  w(n);
  for (const auto& o : options.overrides) w(o);
  std::uint64_t fingerprint = file_fingerprint(options.scene_file);
  w(fingerprint);
}

/// What the runner gathers while shearing: the outputs so far and the summary's measures.
struct ShearRecord {
  std::string series = series_header, columns = columns_header;
  double peak = 0.0, peak_at = 0.0, max_dilation = 0.0, max_inertial = 0.0;
  std::vector<std::array<double, 3>> ratios;  // (displacement, stress ratio, interior stress ratio)
  io::Snapshot initial;
  std::int64_t steps_before_shear = 0;
  double seconds = 0.0;        ///< wall time of the sessions before this one
  double shear_seconds = 0.0;  ///< of which shearing

  void add(const ShearState& s) {
    append_row(series, s);
    if (s.stress_ratio > peak) {
      peak = s.stress_ratio;
      peak_at = s.shear_displacement;
    }
    max_dilation = std::max(max_dilation, s.dilation);
    max_inertial = std::max(max_inertial, s.inertial_number);
    ratios.push_back({s.shear_displacement, s.stress_ratio, s.interior_stress_ratio});
  }

  template <class Archive>
  void serialize(Archive& a) {
    a(series);
    a(columns);
    for (double* v : {&peak, &peak_at, &max_dilation, &max_inertial, &seconds, &shear_seconds}) a(*v);
    a(ratios);
    a(initial.time);
    a(initial.step);
    a(initial.id);
    for (auto* v : {&initial.x, &initial.y, &initial.radius, &initial.rotation, &initial.vx, &initial.vy,
                    &initial.omega, &initial.fx, &initial.fy, &initial.torque, &initial.mass})
      a(*v);
    a(steps_before_shear);
  }
};

/// Rows of columns.csv at one snapshot: each column's particles, where they started shearing
/// and where they are.
void append_columns(std::string& out, double u, const std::vector<std::vector<std::int32_t>>& cols,
                    const io::Snapshot& initial, const io::Snapshot& now) {
  for (std::size_t c = 0; c < cols.size(); ++c)
    for (const std::int32_t tag : cols[c]) {
      const auto t = static_cast<std::size_t>(tag);
      out += mm_label(1e3 * u);
      out += ',';
      append_number(out, static_cast<std::int64_t>(c + 1));
      out += ',';
      append_number(out, now.id[t]);
      for (const double v :
           {initial.x[t], initial.y[t], now.x[t], now.y[t], now.x[t] - initial.x[t], now.y[t] - initial.y[t]}) {
        out += ',';
        append_number(out, 1e3 * v);
      }
      out += '\n';
    }
}

/// The surface profile at the start of shearing (the lower boundary then moves left).
std::string surface_csv(const scene::Profile& p) {
  std::string out = "x_m,y_m\n";
  for (std::size_t k = 0; k < p.size(); ++k) {
    append_number(out, p.x[k]);
    out += ',';
    append_number(out, p.y[k]);
    out += '\n';
  }
  return out;
}

/// One interface shear run, fresh or resumed from a checkpoint.
template <class Model, class Precision>
class ShearRun {
 public:
  ShearRun(const fs::path& source, const InterfaceShearSpec& spec, const RunOptions& options)
      : source_(source), spec_(spec), options_(options), out_(options.out_dir) {
    try {
      test_.emplace(spec);
    } catch (const std::invalid_argument& e) {
      throw InputError(source.string() + ": interface_shear: " + e.what());
    } catch (const std::runtime_error& e) {
      throw InputError(source.string() + ": interface_shear: " + e.what());
    }
    // The servo feeds energy in: no energy audit; the overlap limit of the soft disks.
    monitor_.emplace(test_->world(), scene::MonitorSettings{spec.max_overlap_fraction, spec.safety});
  }

  /// Continues from the rest of a checkpoint whose header the caller has read.
  void restore(StateReader& r) {
    record_.serialize(r);
    monitor_->serialize(r);
    test_->serialize(r);
    if (!r.done()) throw StateError("checkpoint: trailing bytes");
    resumed_ = true;
    checkpoint_u_ = test_->shear_displacement();
  }

  /// A fork (fork_interface_shear): the run continues from `from`'s checkpoint into this run's
  /// directory with `changes`, its time step scaled from the one it had at `safety_was` and its
  /// skin set anew; a new end must lie ahead.
  void fork(const fs::path& from, const std::vector<std::string>& changes, double safety_was) {
    if (!(spec_.shear_displacement > test_->shear_displacement()))
      throw InputError("--set interface_shear.shear_displacement: " + mm_label(1e3 * spec_.shear_displacement) +
                       " mm is not beyond the checkpoint's " + mm_label(1e3 * test_->shear_displacement()) + " mm");
    test_->change_accuracy(safety_was);
    forked_from_ = nlohmann::ordered_json{{"run", from.string()},
                                          {"at_mm", 1e3 * test_->shear_displacement()},
                                          {"shear_wall_seconds_before", record_.shear_seconds},
                                          {"changes", changes}};
  }

  /// The whole run, as `interphase run` makes it: returns the exit status.
  int run() {
    begin();
    if (!prepared()) prepare();
    // From here on an interrupt stops at the next row with a checkpoint; during preparation it
    // ends the process at once (preparation is deterministic, so a rerun gives the same sample).
    const StopRequest interrupt;
    if (shear([&](const ShearState&) { return interrupt.requested(); })) return 0;
    std::cerr << "interphase: " << (interrupt.requested() ? "interrupted" : "stopped") << " at "
              << mm_label(1e3 * test_->shear_displacement()) << " mm of shear; the outputs so far and "
              << (out_ / checkpoint_name).string() << " are written; finish with: interphase run --resume "
              << out_.string() << "\n";
    return interrupt.requested() ? exit_interrupted : 0;
  }

  /// The run directory, and for a resumed run its ParaView series so far.
  void begin() {
    fs::create_directories(out_ / "snapshots");
    if (resumed_) relist_paraview_frames();
  }

  /// Whether the sample is prepared (by prepare(), or in the checkpoint resumed from).
  [[nodiscard]] bool prepared() const noexcept { return resumed_ || prepared_; }

  /// Prepares the sample and writes the start of shearing: its snapshot and frame,
  /// surface.csv and the first checkpoint.
  void prepare() {
    prepare([] { return false; });
  }
  /// The same, asking `interrupted()` as preparation goes (every few thousand steps): true ends
  /// it with PreparationInterrupted, and the sample is lost.
  template <class Interrupted>
  void prepare(Interrupted&& interrupted) {
    auto& test = *test_;
    auto& world = test.world();
    Progress progress(options_.progress, 1);
    status_.update({"preparing", 0.0, 1e3 * spec_.shear_displacement});
    try {
      test.prepare([&](const char* stage, double fraction) {
        if (interrupted()) throw PreparationInterrupted("interface shear: the preparation was interrupted");
        monitor_->check_health(world);
        progress.report(fraction, [&] { return std::string(stage) + ", step " + std::to_string(world.steps()); });
      });
    } catch (const InstabilityError& e) {
      progress.finish();
      status_.update({"unstable", 0.0, 1e3 * spec_.shear_displacement});
      throw unstable(e);
    }
    progress.finish();
    const scene::PreparationReport prep = test.preparation();
    if (prep.radius_fraction < 1.0)
      std::cerr << "interphase: WARNING: the grains stopped growing at " << prep.radius_fraction
                << " of their size (the wall stress reached expansion_stress_factor times the target); the sample is "
                   "finer than asked\n";
    if (!prep.converged)
      std::cerr << "interphase: warning: consolidation did not settle within " << spec_.max_preparation_steps
                << " steps (unbalanced force ratio " << prep.unbalanced_force_ratio << ", limit "
                << spec_.unbalanced_force_limit << "); shearing anyway\n";
    monitor_->reset_record();  // summary.json reports the shear's deepest overlap and stiffest contacts
    record_.initial = io::snapshot_of(world);
    record_.steps_before_shear = world.steps();
    write_state(world, "start", 0.0, record_.initial);
    write_due_frames(world, 0.0);
    io::write_file_atomically(out_ / "surface.csv", surface_csv(test.surface()));
    write_checkpoint(0.0);
    prepared_ = true;
  }

  /// Shears the prepared sample on from where it stands. After each row of series.csv short of
  /// the end, `stop_requested(row)`, the stop displacement (options.stop_at) or a shear past it
  /// ends the call with series.csv, columns.csv and a checkpoint written: it returns false, and
  /// a later call continues. At the end of the shear the run is finished (final snapshot, summary.json,
  /// bands, figures) and it returns true.
  template <class StopRequested>
  bool shear(StopRequested&& stop_requested) {
    auto& test = *test_;
    auto& world = test.world();
    const auto shear_start = clock::now();
    auto last_checkpoint = shear_start;
    bool stopped = false, requested = false;
    Progress progress(options_.progress, 1);
    const double done_before = test.shear_displacement();
    try {
      test.shear(
          [&](const ShearState& s) {
            record_.add(s);
            write_due_frames(world, s.shear_displacement);
            status_.update({"shearing", 1e3 * s.shear_displacement, 1e3 * spec_.shear_displacement});
            progress.report((s.shear_displacement - done_before) / (spec_.shear_displacement - done_before), [&] {
              return "shearing, " + mm_label(1e3 * s.shear_displacement) + " of " +
                     mm_label(1e3 * spec_.shear_displacement) + " mm";
            });
            requested = stop_requested(s);
          },
          [&](double u) {
            io::Snapshot snap = io::snapshot_of(world);
            write_state(world, fs::path(snapshot_file_name(1e3 * u)).stem().string(), 1e3 * u, snap);
            append_columns(record_.columns, u, test.columns(), record_.initial, snap);
            taken_.emplace_back(1e3 * u, std::move(snap));
          },
          [&] {
            monitor_stiffness();
            const auto now = clock::now();
            const bool due =
                spec_.checkpoint_minutes > 0.0 && seconds(now - last_checkpoint) >= 60.0 * spec_.checkpoint_minutes;
            // A request at the last row is too late to stop: the run finishes.
            stopped = !test.finished() &&
                      (requested || (options_.stop_at && test.shear_displacement() >= *options_.stop_at - 1e-15));
            if (due || stopped) {
              write_checkpoint(seconds(now - shear_start));
              write_series();  // the rows so far, to look at while the run goes on
              last_checkpoint = now;
            }
            return stopped;
          });
    } catch (const InstabilityError& e) {
      // Keep the rows up to the failure beside the last checkpoint, for the post-mortem.
      progress.finish();
      write_series();
      status_.update({"unstable", 1e3 * test.shear_displacement(), 1e3 * spec_.shear_displacement});
      throw unstable(e);
    }
    progress.finish();
    write_series();
    record_.shear_seconds += seconds(clock::now() - shear_start);
    if (stopped) {
      status_.update({"stopped", 1e3 * test.shear_displacement(), 1e3 * spec_.shear_displacement});
      return false;
    }
    finish();
    return true;
  }

  [[nodiscard]] InterfaceShearTest<Model, Precision>& test() noexcept { return *test_; }
  [[nodiscard]] const InterfaceShearTest<Model, Precision>& test() const noexcept { return *test_; }
  [[nodiscard]] bool finished() const noexcept { return final_.has_value(); }
  [[nodiscard]] const std::string& series_csv() const noexcept { return record_.series; }
  /// summary.json: as the finished run wrote it (with its band thickness), or as it stands.
  [[nodiscard]] std::string summary_text() const { return (finished() ? summary_ : summary()).dump(2) + "\n"; }
  /// Where a later shear() stops (options.stop_at), m; nullopt: the end.
  void stop_at(std::optional<double> u) noexcept { options_.stop_at = u; }

 private:
  /// The end of the shear: the final snapshot and frame, summary.json, the band study, the
  /// figures; the checkpoint is removed.
  void finish() {
    auto& test = *test_;
    auto& world = test.world();
    final_ = io::snapshot_of(world);
    write_state(world, "final", 1e3 * test.shear_displacement(), *final_);
    write_due_frames(world, spec_.shear_displacement);  // the last frame, if no row reached the end
    record_.seconds += seconds(clock::now() - session_start_);
    write_summary();
    fs::remove(out_ / checkpoint_name);
    analyse_bands();
    if (options_.figures && draw_run_figures(out_, std::cout) && fs::exists(out_ / "figures" / "shear.mp4"))
      fs::remove_all(out_ / "frames");  // drawn into the animation, whose frames they were
    else if (options_.figures && fs::exists(out_ / "figures" / "shear.gif"))
      fs::remove_all(out_ / "frames");
    status_.update({"finished", 1e3 * test.shear_displacement(), 1e3 * spec_.shear_displacement});
  }

  using clock = std::chrono::steady_clock;
  static double seconds(clock::duration d) { return std::chrono::duration<double>(d).count(); }

  /// At every row: the health check (a NaN or a runaway overlap stops the run with exit status
  /// 3; the last checkpoint stays) and the stiffness monitor.
  void monitor_stiffness() {
    const auto& world = test_->world();
    monitor_->check_health(world);
    if (const auto warning = monitor_->check_stiffness(world))
      std::cerr << "\ninterphase: warning: " << *warning << "; lower interface_shear.safety\n";
  }

  /// `e` with what to look at: the last good state (written now) and the step's margin.
  InstabilityError unstable(const InstabilityError& e) const {
    const fs::path kept = out_ / "snapshots" / "last-good.csv";
    std::ostringstream m;
    m << e.what() << ". The time step is " << test_->world().time_step()
      << " s (interface_shear.safety = " << spec_.safety << " of the critical step planned at the working force).";
    if (const io::Snapshot* good = monitor_->last_good()) {
      io::write_snapshot_csv(kept, *good);
      m << " The last state that passed the check (step " << monitor_->last_good_step() << ") is in " << kept.string()
        << ".";
    }
    return InstabilityError(m.str());
  }

  /// The shear band study of the finished run (core/analysis/band_study.hpp), as `interphase
  /// bands` makes it but from what the run holds: strain grids of both methods at every
  /// snapshot, the band measures and orientations, and shear_band_thickness_d50 in
  /// summary.json. A run too short for them (no snapshot past the peak, say) keeps its data and
  /// says why.
  void analyse_bands() {
    std::ostringstream report;
    try {
      const analysis::InterfaceShearRecord record = band_record();
      const analysis::BandStudy study = analysis::band_study(record);
      write_band_study(out_, study, summary_, report);
      if (options_.figures) run_plot_script("bands.py", out_, report);
      std::cout << report.str();
    } catch (const InputError& e) {
      std::cerr << "interphase: warning: shear band measures not computed: " << e.what() << "\n";
    }
  }

  /// The study's record: the geometry of the spec and the surface, the peaks of summary.json,
  /// the rows of columns.csv and the snapshots, each as its file gives it (the CSV files hold
  /// the shortest text that reads back to each double, so the values are the ones in memory).
  /// A resumed run reads the snapshots of its earlier sessions back from their files. Checked
  /// as `interphase bands` checks a run directory, with the same messages.
  /// The stress ratio's peaks, shear displacements in mm: the largest, and the paper's (Figure
  /// 3.4: the first maximum before softening, on the series smoothed over 0.1 mm; the largest
  /// may be a later stick-slip spike); and where the stiff rise ends, where the paper sees
  /// localisation begin (section 3.4.1).
  struct Peaks {
    std::optional<analysis::PeakAt> first;
    std::optional<analysis::PeakAt> first_interior;  ///< over the interior asperities, if there are any
    analysis::PeakAt largest;
    std::optional<double> onset_mm;
  };
  [[nodiscard]] Peaks peaks() const {
    std::vector<double> u, r;
    std::vector<double> interior;
    for (const auto& [d, s, i] : record_.ratios) {
      u.push_back(d);
      r.push_back(s);
      interior.push_back(i);
    }
    Peaks p;
    p.largest = {record_.peak, 1e3 * record_.peak_at};
    const analysis::StressPeak first = analysis::first_peak(u, r, 0.1e-3);
    if (first.found && std::isfinite(first.ratio)) p.first = analysis::PeakAt{first.ratio, 1e3 * first.displacement};
    const auto seg = test_->interior_segments();
    if (seg[1] > seg[0]) {
      const analysis::StressPeak inner = analysis::first_peak(u, interior, 0.1e-3);
      if (inner.found && std::isfinite(inner.ratio))
        p.first_interior = analysis::PeakAt{inner.ratio, 1e3 * inner.displacement};
    }
    if (const auto onset = analysis::onset_of_nonlinearity(u, r, 0.2e-3)) p.onset_mm = 1e3 * *onset;
    return p;
  }

  /// The top of the rough surface at rest, m (0 for a flat base).
  [[nodiscard]] double surface_top() const {
    const auto& y = test_->surface().y;
    return y.empty() ? 0.0 : *std::max_element(y.begin(), y.end());
  }

  analysis::InterfaceShearRecord band_record() const {
    namespace an = analysis;
    const fs::path snaps = out_ / "snapshots";
    an::InterfaceShearRecord r;
    r.frame.d50 = spec_.d50();
    r.frame.rough_x0 = spec_.dead_zone;
    r.frame.rough_x1 = spec_.length - spec_.dead_zone;
    r.frame.box_height = spec_.height;
    r.frame.surface_top = surface_top();
    const scene::Profile& surface = test_->surface();
    for (std::size_t k = 0; k < surface.size(); ++k) r.surface.push_back({surface.x[k], surface.y[k]});
    const Peaks p = peaks();
    r.first_peak = p.first;
    r.largest_peak = p.largest;
    r.columns = column_rows(record_.columns, out_ / "columns.csv");

    // start.csv as read back, its particles on the lines after the header.
    io::SnapshotFile start{record_.initial, (snaps / "start.csv").string(), {}, "csv"};
    for (std::size_t k = 0; k < start.snapshot.size(); ++k) start.line.push_back(k + 2);
    // One snapshot per label, the last taken under it, as in the directory.
    std::vector<std::pair<std::string, io::SnapshotFile>> by_label;
    const auto add = [&](double u_mm, io::SnapshotFile file) {
      const std::string label = mm_label(u_mm);
      const auto same = std::find_if(by_label.begin(), by_label.end(), [&](const auto& s) { return s.first == label; });
      if (same != by_label.end())
        same->second = std::move(file);
      else
        by_label.emplace_back(label, std::move(file));
    };
    for (const auto& [u_mm, snap] : taken_) add(u_mm, {snap, (snaps / snapshot_file_name(u_mm)).string(), {}, "csv"});
    std::vector<double> listed;
    for (const double u : spec_.snapshot_displacements) listed.push_back(1e3 * u);
    if (resumed_)
      for (const double u_mm : listed) {
        const fs::path file = snaps / snapshot_file_name(u_mm);
        const bool held =
            std::any_of(by_label.begin(), by_label.end(), [&](const auto& s) { return s.first == mm_label(u_mm); });
        if (!held && fs::exists(file)) add(u_mm, io::read_snapshot(file));
      }
    std::vector<double> taken;
    for (const auto& [label, file] : by_label)
      if (const auto u = mm_of_label(label)) {
        r.snapshots.push_back({*u, label, io::aligned_to(start, file)});
        taken.push_back(*u);
      }
    check_snapshots(snaps, listed, taken);
    std::sort(r.snapshots.begin(), r.snapshots.end(),
              [](const an::ShearSnapshot& a, const an::ShearSnapshot& b) { return a.u_mm < b.u_mm; });
    check_column(out_ / "columns.csv", r.columns, an::BandStudyOptions{}.column);
    if (final_)
      r.final = an::ShearSnapshot{std::numeric_limits<double>::quiet_NaN(), "final",
                                  io::aligned_to(start, {*final_, (snaps / "final.csv").string(), {}, "csv"})};
    r.start = record_.initial;
    return r;
  }

  /// Snapshot `snap` of `world`, snapshots/NAME.csv, at `u_mm` of shear, with its contacts and
  /// coarse-grained fields beside it (NAME-contacts.csv, NAME-fields.csv and .vti: the kernel's
  /// default width on the strain grid's default spacing, against the start of shearing) and
  /// its frame for ParaView (paraview/, listed in run.pvd at u_mm).
  template <class World>
  void write_state(const World& world, const std::string& name, double u_mm, const io::Snapshot& snap) {
    const fs::path file = out_ / "snapshots" / (name + ".csv");
    io::write_snapshot_csv(file, snap);
    const std::vector<ContactRecord> contacts = world.contacts();
    io::write_contacts_csv(io::contacts_beside(file), contacts);
    fields::FieldOptions options;
    options.thickness = spec_.out_of_plane();
    const bool start = &snap == &record_.initial;
    const fields::CoarseFields f = fields::coarse_fields(snap, &contacts, start ? nullptr : &record_.initial, options);
    const fs::path grid = io::fields_beside(file);
    io::write_fields(grid, f);
    paraview_.write(
        {u_mm, name, &snap, start ? nullptr : &record_.initial, contacts, world.walls(), io::vti_beside(grid)});
  }

  /// The animation's frames due by shear displacement `u` (m): frame k of N at k D / (N - 1),
  /// D the whole shear, written when the run draws its figures. frames/frame-KKKK.csv has each
  /// grain's x,y,radius and ux since the start (m, in the start's order);
  /// frame-KKKK-chains.csv the pair contacts whose normal force exceeds the mean (i,j their rows,
  /// fn in N); frames.csv each frame's displacement in mm.
  template <class World>
  void write_due_frames(const World& world, double u) {
    const int n = spec_.frames;
    if (!options_.figures || n < 2) return;
    const double step = spec_.shear_displacement / (n - 1);
    // Resumed: the earlier sessions wrote the frames due by the checkpoint's row (each one at
    // the first row at or past it, as here).
    if (next_frame_ < 0) next_frame_ = resumed_ ? static_cast<int>(std::floor((checkpoint_u_ + 1e-12) / step)) + 1 : 0;
    const fs::path dir = out_ / "frames";
    while (next_frame_ < n && u >= next_frame_ * step - 1e-12) {
      fs::create_directories(dir);
      const io::Snapshot now = io::snapshot_of(world);
      std::string grains = "x,y,radius,ux\n";
      for (std::size_t k = 0; k < now.size(); ++k) {
        for (const double v : {now.x[k], now.y[k], now.radius[k]}) {
          io::append_number(grains, v);
          grains += ',';
        }
        io::append_number(grains, now.x[k] - record_.initial.x[k]);
        grains += '\n';
      }
      std::unordered_map<std::int64_t, std::int64_t> row;
      for (std::size_t k = 0; k < now.size(); ++k) row.emplace(now.id[k], static_cast<std::int64_t>(k));
      const std::vector<ContactRecord> contacts = world.contacts();
      double mean = 0.0, pairs = 0.0;
      for (const ContactRecord& c : contacts)
        if (!c.with_wall()) mean += c.fn, pairs += 1.0;
      mean = pairs > 0.0 ? mean / pairs : 0.0;
      std::string chains = "i,j,fn\n";
      for (const ContactRecord& c : contacts) {
        if (c.with_wall() || !(c.fn > mean)) continue;
        io::append_number(chains, row.at(c.i));
        chains += ',';
        io::append_number(chains, row.at(c.j));
        chains += ',';
        io::append_number(chains, c.fn);
        chains += '\n';
      }
      char name[32];
      std::snprintf(name, sizeof name, "frame-%04d", next_frame_);
      io::write_file_atomically(dir / (std::string(name) + ".csv"), grains);
      io::write_file_atomically(dir / (std::string(name) + "-chains.csv"), chains);
      std::string list = "frame,shear_displacement_mm\n";
      for (int k = 0; k <= next_frame_; ++k) {
        io::append_number(list, static_cast<std::int64_t>(k));
        list += ',';
        io::append_number(list, 1e3 * k * step);
        list += '\n';
      }
      io::write_file_atomically(dir / "frames.csv", list);
      ++next_frame_;
    }
  }

  /// A resumed run's ParaView series: the frames its earlier sessions wrote (the start and the
  /// snapshots up to the checkpoint's displacement), listed again.
  void relist_paraview_frames() {
    const auto grid_of = [&](const std::string& name) {
      return io::vti_beside(io::fields_beside(out_ / "snapshots" / (name + ".csv")));
    };
    paraview_.list(0.0, "start", grid_of("start"));
    for (const double u : spec_.snapshot_displacements)
      if (u <= test_->shear_displacement()) {
        const std::string name = fs::path(snapshot_file_name(1e3 * u)).stem().string();
        paraview_.list(1e3 * u, name, grid_of(name));
      }
  }

  void write_series() const {
    io::write_file_atomically(out_ / "series.csv", record_.series);
    io::write_file_atomically(out_ / "columns.csv", record_.columns);
  }

  /// The checkpoint, its clock including this session so far (`sheared` seconds of shearing).
  void write_checkpoint(double sheared) {
    ShearRecord record = record_;
    record.seconds += seconds(clock::now() - session_start_);
    record.shear_seconds += sheared;
    StateWriter w;
    write_checkpoint_header(w, options_);
    record.serialize(w);
    monitor_->serialize(w);
    test_->serialize(w);
    io::write_file_atomically(out_ / checkpoint_name, w.bytes());
  }

  void write_summary() {
    if (record_.max_inertial > spec_.quasi_static_limit)
      std::cerr << "interphase: WARNING: the largest inertial number " << record_.max_inertial
                << " exceeds quasi_static_limit = " << spec_.quasi_static_limit
                << ": the test was not quasi-static; lower shear_velocity\n";
    summary_ = summary();
    io::write_file_atomically(out_ / "summary.json", summary_.dump(2) + "\n");  // the band study adds its thickness
  }

  /// summary.json of the run so far.
  [[nodiscard]] nlohmann::ordered_json summary() const {
    const auto& test = *test_;
    const auto& world = test.world();
    const scene::PreparationReport& prep = test.preparation();
    // Residual: the mean stress ratio over the last fifth of the shear displacement.
    double residual = 0.0, residual_interior = 0.0;
    std::size_t n_residual = 0;
    for (const auto& [u, r, i] : record_.ratios)
      if (u >= 0.8 * spec_.shear_displacement) {
        residual += r;
        residual_interior += i;
        ++n_residual;
      }
    residual = n_residual > 0 ? residual / static_cast<double>(n_residual) : 0.0;
    residual_interior = n_residual > 0 ? residual_interior / static_cast<double>(n_residual) : 0.0;

    const scene::Roughness rough = test.surface_roughness();
    const double d50 = spec_.d50();
    const double steps = static_cast<double>(world.steps());
    const double shear_steps = steps - static_cast<double>(record_.steps_before_shear);
    nlohmann::ordered_json j;
    j["interphase_version"] = version_string;
    j["scene"] = source_.string();
    j["scene_type"] = "interface_shear";
    j["model"] = Model::describe();
    j["precision"] = std::string(Precision::name);
    j["particles"] = world.size();
    j["steps"] = world.steps();
    j["preparation_steps"] = record_.steps_before_shear;
    j["dt_s"] = world.time_step();
    j["rayleigh_dt_s"] = world.rayleigh_step();
    j["max_overlap_ratio"] = monitor_->max_overlap_ratio();
    j["smallest_critical_step_s"] = std::isfinite(monitor_->smallest_critical())
                                        ? nlohmann::json(monitor_->smallest_critical())
                                        : nlohmann::json(nullptr);
    j["wall_seconds"] = record_.seconds;
    j["particle_steps_per_second"] =
        record_.seconds > 0.0 ? static_cast<double>(world.size()) * steps / record_.seconds : 0.0;
    j["shear_wall_seconds"] = record_.shear_seconds;
    j["shear_particle_steps_per_second"] =
        record_.shear_seconds > 0.0 ? static_cast<double>(world.size()) * shear_steps / record_.shear_seconds : 0.0;
    j["threads"] = omp_get_max_threads();
    j["kernel_isa"] = kernel_isa_name(kernel_isa());
    j["resumed"] = resumed_;
    if (!forked_from_.is_null()) j["forked_from"] = forked_from_;
    const Peaks p = peaks();
    j["peak_stress_ratio"] = p.largest.ratio;
    j["shear_displacement_at_peak_mm"] = p.largest.u_mm;
    j["first_peak_stress_ratio"] = p.first ? nlohmann::json(p.first->ratio) : nlohmann::json(nullptr);
    j["shear_displacement_at_first_peak_mm"] = p.first ? nlohmann::json(p.first->u_mm) : nlohmann::json(nullptr);
    j["onset_of_nonlinearity_mm"] = p.onset_mm ? nlohmann::json(*p.onset_mm) : nlohmann::json(nullptr);
    j["residual_stress_ratio"] = residual;
    // Over the interior asperities (the first and last left out): what the leading tooth adds.
    const bool interior = test.interior_segments()[1] > test.interior_segments()[0];
    j["first_peak_interior_stress_ratio"] =
        p.first_interior ? nlohmann::json(p.first_interior->ratio) : nlohmann::json(nullptr);
    j["residual_interior_stress_ratio"] = interior ? nlohmann::json(residual_interior) : nlohmann::json(nullptr);
    j["max_dilation_mm"] = 1e3 * record_.max_dilation;
    j["max_inertial_number"] = record_.max_inertial;
    j["quasi_static_limit"] = spec_.quasi_static_limit;
    j["shear_velocity_m_per_s"] = test.shear_velocity();
    j["density_scaling"] = spec_.density_scaling;
    j["out_of_plane_thickness_m"] = spec_.out_of_plane();
    j["d50_m"] = d50;
    j["box"] = {{"length_m", spec_.length}, {"height_m", spec_.height}, {"dead_zone_m", spec_.dead_zone}};
    j["sample_height_m"] = test.top_at_start();
    j["surface_top_m"] = surface_top();
    std::vector<double> snapshots_mm;
    for (const double u : spec_.snapshot_displacements) snapshots_mm.push_back(1e3 * u);
    j["snapshots_mm"] = snapshots_mm;
    j["porosity"] = prep.porosity;
    j["target_porosity"] = spec_.target_porosity;
    j["preparation"] = {{"expansion_steps", prep.expansion_steps},
                        {"consolidation_steps", prep.consolidation_steps},
                        {"radius_fraction_reached", prep.radius_fraction},
                        {"normal_stress_kpa", 1e-3 * prep.normal_stress},
                        {"unbalanced_force_ratio", prep.unbalanced_force_ratio},
                        {"unbalanced_force_limit", spec_.unbalanced_force_limit},
                        {"kinetic_energy_j", prep.kinetic_energy},
                        {"converged", prep.converged}};
    j["roughness"] = {{"rt_d50", rough.rt / d50}, {"r_max_d50", rough.r_max_l / d50}, {"rn", rough.rn}};
    return j;
  }

  fs::path source_;
  InterfaceShearSpec spec_;
  RunOptions options_;
  fs::path out_;
  io::ParaviewSeries paraview_{out_};  ///< after out_, which it is built from
  int next_frame_ = -1;                ///< the animation's next frame; -1: not yet known
  double checkpoint_u_ = 0.0;          ///< the shear displacement a resumed run's checkpoint holds, m
  std::optional<InterfaceShearTest<Model, Precision>> test_;
  ShearRecord record_;
  bool resumed_ = false;
  bool prepared_ = false;
  nlohmann::ordered_json forked_from_;  ///< null unless this run is a fork
  std::optional<scene::RunMonitor<World<Model, Precision>>> monitor_;
  std::vector<std::pair<double, io::Snapshot>> taken_;  ///< (mm, state) of this session's shear snapshots
  std::optional<io::Snapshot> final_;                   ///< the end of the shear
  nlohmann::ordered_json summary_;                      ///< summary.json as written
  clock::time_point session_start_ = clock::now();
  RunStatusFile status_{options_.status_file};
};

/// f(ShearRun&&) for the scene's model bundle and precision policy.
template <class F>
int with_shear_run(const fs::path& source, const InterfaceShearSpec& s, const RunOptions& o, F&& f) {
  auto pick = [&]<class Model>() {
    if (s.precision == InterfaceShearSpec::Precision::mixed) return f(ShearRun<Model, MixedPrecision>(source, s, o));
    return f(ShearRun<Model, DoublePrecision>(source, s, o));
  };
  return s.rolling ? pick.template operator()<FullModel>() : pick.template operator()<NoRollingModel>();
}

}  // namespace

int run_interface_shear(const scene::SceneSpec& spec, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const InterfaceShearSpec& s = *spec.interface_shear;
  RunOptions o = options;
  if (o.scene_file.empty()) o.scene_file = spec.source;
  return with_shear_run(spec.source, s, o, [](auto&& run) { return run.run(); });
}

namespace {

/// The keys a fork may change: how accurately the rest of the run is computed, and where it
/// ends. Anything else would make the fork another test than the one its checkpoint holds.
constexpr std::array<std::string_view, 3> fork_keys{"interface_shear.safety", "interface_shear.skin_d50",
                                                    "interface_shear.shear_displacement"};

std::string key_of(const std::string& assignment) { return assignment.substr(0, assignment.find('=')); }

/// The checkpoint in `dir`, read whole; InputError naming what is missing.
std::string checkpoint_bytes(const fs::path& dir) {
  const fs::path file = dir / checkpoint_name;
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    if (fs::exists(dir / "summary.json"))
      throw InputError(dir.string() +
                       ": the run has finished (summary.json is there, no checkpoint): nothing to resume");
    throw InputError(file.string() + ": no checkpoint to resume from");
  }
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return buffer.str();
}

/// Continues the run whose checkpoint is in options.out_dir: resumed as it was when `changes`
/// is empty, else as a fork of `from` with those overrides added to the run's own.
int continue_interface_shear(const fs::path& from, const std::vector<std::string>& changes, RunOptions options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const fs::path file = options.out_dir / checkpoint_name;
  const std::string bytes = checkpoint_bytes(options.out_dir);
  try {
    StateReader r(bytes);
    r.expect("interphase checkpoint", checkpoint_format);
    std::string scene;
    r(scene);
    std::uint64_t n = 0;
    r(n);
    if (n > 10000) throw StateError("checkpoint: corrupt header");
    std::vector<std::string> overrides(static_cast<std::size_t>(n));
    for (auto& o : overrides) r(o);
    std::uint64_t fingerprint = 0;
    r(fingerprint);
    const std::vector<std::string> began_with = overrides;
    // A fork's changes replace the run's overrides of the same keys.
    std::erase_if(overrides, [&](const std::string& o) {
      return std::any_of(changes.begin(), changes.end(), [&](const std::string& c) { return key_of(c) == key_of(o); });
    });
    overrides.insert(overrides.end(), changes.begin(), changes.end());
    options.overrides = overrides;
    options.scene_file = scene;
    if (!fs::exists(scene)) throw InputError(file.string() + ": the run's scene file " + scene + " is gone");
    if (file_fingerprint(scene) != fingerprint)
      throw InputError(file.string() + ": the scene file " + scene +
                       " has changed since the run began; resuming would mix two scenes");
    const scene::SceneSpec spec = load_scene(scene, options.overrides);
    if (!spec.interface_shear)
      throw InputError(file.string() + ": the checkpoint's scene is not an interface shear test");
    const InterfaceShearSpec& s = *spec.interface_shear;
    const double safety_was = changes.empty() ? s.safety : load_scene(scene, began_with).interface_shear->safety;
    return with_shear_run(spec.source, s, options, [&](auto&& run) {
      run.restore(r);
      if (!changes.empty()) run.fork(from, changes, safety_was);
      return run.run();
    });
  } catch (const StateError& e) {
    throw InputError(file.string() + ": " + e.what());
  }
}

}  // namespace

int resume_interface_shear(const fs::path& dir, RunOptions options) {
  options.out_dir = dir;
  return continue_interface_shear(dir, {}, std::move(options));
}

int fork_interface_shear(const fs::path& dir, const std::vector<std::string>& changes, RunOptions options) {
  for (const auto& c : changes)
    if (std::find(fork_keys.begin(), fork_keys.end(), key_of(c)) == fork_keys.end()) {
      std::string allowed;
      for (const auto k : fork_keys) allowed += (allowed.empty() ? "" : ", ") + std::string(k);
      throw InputError("--set " + c + ": a fork may change only " + allowed +
                       "; the rest of the run is its checkpoint's");
    }
  const fs::path to = options.out_dir;
  std::error_code ec;
  if (fs::equivalent(dir, to, ec))
    throw InputError("--out " + to.string() + ": is the run being forked; a fork writes a new directory");
  if (fs::exists(to) && !fs::is_empty(to))
    throw InputError("--out " + to.string() + ": exists and is not empty; a fork writes a new directory");
  (void)checkpoint_bytes(dir);  // the same messages as --resume, before anything is written
  fs::create_directories(to);
  fs::copy(dir, to, fs::copy_options::recursive | fs::copy_options::overwrite_existing);
  try {
    return continue_interface_shear(dir, changes, std::move(options));
  } catch (const InputError&) {
    fs::remove_all(to);  // a refused fork leaves nothing behind
    throw;
  }
}

namespace {

template <class Model, class Precision>
class ShearSession final : public InterfaceShearSession {
 public:
  ShearSession(const fs::path& source, const InterfaceShearSpec& spec, const RunOptions& options)
      : run_(source, spec, options), world_(run_.test().world()) {
    run_.begin();
  }

  void prepare(const std::function<bool()>& interrupted) override {
    if (lost_)
      throw InputError("interface shear: the preparation was interrupted and the sample lost; open the test again");
    if (run_.prepared()) throw InputError("interface shear: the sample is prepared already");
    try {
      run_.prepare(interrupted);
    } catch (const PreparationInterrupted&) {
      lost_ = true;
      throw;
    }
  }
  [[nodiscard]] bool prepared() const noexcept override { return run_.prepared(); }
  bool shear(std::optional<double> until, const std::function<bool(const ShearState&)>& on_row) override {
    if (!run_.prepared()) throw InputError("interface shear: prepare() the sample before shearing it");
    if (run_.finished()) throw InputError("interface shear: the shear is finished");
    run_.stop_at(until);
    return run_.shear(on_row);
  }
  [[nodiscard]] double shear_displacement() const override { return run_.test().shear_displacement(); }
  [[nodiscard]] bool finished() const noexcept override { return run_.finished(); }
  [[nodiscard]] const std::string& series_csv() const noexcept override { return run_.series_csv(); }
  [[nodiscard]] std::string summary_json() const override { return run_.summary_text(); }
  [[nodiscard]] AnyWorld& world() noexcept override { return world_; }

 private:
  ShearRun<Model, Precision> run_;
  AnyWorldOf<World<Model, Precision>> world_;
  bool lost_ = false;  ///< an interrupted preparation left the sample half made
};

}  // namespace

std::unique_ptr<InterfaceShearSession> open_interface_shear(const scene::SceneSpec& spec, const RunOptions& options) {
  if (options.threads > 0) omp_set_num_threads(options.threads);
  const InterfaceShearSpec& s = *spec.interface_shear;
  RunOptions o = options;
  if (o.scene_file.empty()) o.scene_file = spec.source;
  auto pick = [&]<class Model>() -> std::unique_ptr<InterfaceShearSession> {
    if (s.precision == InterfaceShearSpec::Precision::mixed)
      return std::make_unique<ShearSession<Model, MixedPrecision>>(spec.source, s, o);
    return std::make_unique<ShearSession<Model, DoublePrecision>>(spec.source, s, o);
  };
  return s.rolling ? pick.template operator()<FullModel>() : pick.template operator()<NoRollingModel>();
}

}  // namespace interphase::cli
