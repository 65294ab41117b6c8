// Checkpoint and restart: the state after a completed load stage in
// checkpoint.h5, continued by `pdfe --restart FOLDER` to the same fields,
// history and summary as an uninterrupted run. The model itself is not
// stored: it is rebuilt from parameters.prm, which gives the same particles,
// bonds and stiffnesses; the checkpoint holds what the load history changed
// (the broken bonds, the displacement, the load that debris lost, the
// counters and the history), the scene entries it was made with and a digest
// of the model, behind a checksum (io::write_checkpoint_file). A restart
// reads it whole and checks it before anything is built (doc/theory.md §13).
#include <pdfe/base/exceptions.h>
#include <pdfe/base/messages.h>
#include <pdfe/io/checkpoint_file.h>
#include <pdfe/simulator/simulator.h>
#include <pdfe/solvers/load_protocol.h>

#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

namespace pdfe::simulator
{
  namespace
  {
    /// The first line of checkpoint.h5's header; a file of another format is refused.
    const std::string checkpoint_format = "pdfe checkpoint 5";

    std::string
    join(const std::vector<std::string> &parts)
    {
      std::string s;
      for (const auto &p : parts)
        s += (s.empty() ? "" : "\n") + p;
      return s;
    }

    std::vector<std::string>
    lines(const std::string &text)
    {
      std::vector<std::string> v;
      std::istringstream       in(text);
      for (std::string line; std::getline(in, line);)
        v.push_back(line);
      return v;
    }

    std::string
    trim(const std::string &s)
    {
      const auto first = s.find_first_not_of(" \t"), last = s.find_last_not_of(" \t");
      return first == std::string::npos ? "" : s.substr(first, last - first + 1);
    }

    /**
     * The entries of @p effective_parameters (deal.II's ShortPRM, as
     * parameters.prm has them) that shape a run's state, "Section/Entry"
     * and value: every entry but entries_a_restart_may_change.
     */
    std::vector<std::pair<std::string, std::string>>
    state_entries(const std::string &effective_parameters)
    {
      std::vector<std::pair<std::string, std::string>> entries;
      std::string                                      section; // "A/B/"
      for (const auto &raw : lines(effective_parameters))
        {
          const std::string line = trim(raw);
          if (line.rfind("subsection ", 0) == 0)
            section += trim(line.substr(11)) + "/";
          else if (line == "end")
            section.erase(section.find_last_of('/', section.size() - 2) == std::string::npos ?
                            0 :
                            section.find_last_of('/', section.size() - 2) + 1);
          else if (const auto equal = line.find('='); line.rfind("set ", 0) == 0 && equal != std::string::npos)
            {
              const std::string path = section + trim(line.substr(4, equal - 4));
              if (std::find(entries_a_restart_may_change.begin(), entries_a_restart_may_change.end(), path) ==
                  entries_a_restart_may_change.end())
                entries.emplace_back(path, trim(line.substr(equal + 1)));
            }
        }
      return entries;
    }

    std::string
    as_text(const std::vector<std::pair<std::string, std::string>> &entries)
    {
      std::string text;
      for (const auto &[path, value] : entries)
        text += path + " = " + value + "\n";
      return text;
    }

    std::string
    shown(const std::string &value)
    {
      return value.empty() ? "(empty)" : value;
    }

    /// InputError: what the checkpoint @p path holds as @p what does not fit the model it continues.
    [[noreturn]] void
    does_not_fit(const std::string &path, const std::string &what)
    {
      throw InputError(path + ": " + what + " does not fit the model it continues");
    }

    /// The entries a restart may change, as a message names them.
    std::string
    entries_that_may_change()
    {
      std::string may;
      for (const std::string e : entries_a_restart_may_change)
        may += e + (e == "Output/Directory" ? " (--output), " : ", ");
      return may + "--threads and --stop-after";
    }

    /// The checkpoint's arrays, each taken with its kind and size checked.
    class Items
    {
    public:
      Items(const io::CheckpointData &data_, const std::string &path_)
        : data(data_)
        , path(path_)
      {}

      const std::vector<double> &
      reals(const std::string &name) const
      {
        return find(data.reals, name);
      }
      const std::vector<unsigned int> &
      counts(const std::string &name) const
      {
        return find(data.counts, name);
      }
      const std::string &
      text(const std::string &name) const
      {
        return find(data.texts, name);
      }
      double
      real(const std::string &name) const
      {
        return single(reals(name), name);
      }
      unsigned int
      count(const std::string &name) const
      {
        return single(counts(name), name);
      }
      /// does_not_fit() for this checkpoint.
      [[noreturn]] void
      mismatch(const std::string &what) const
      {
        does_not_fit(path, what);
      }

    private:
      const io::CheckpointData &data;
      const std::string        &path;

      template <typename Map>
      const typename Map::mapped_type &
      find(const Map &map, const std::string &name) const
      {
        const auto it = map.find(name);
        if (it == map.end())
          throw InputError(path + ": not a pdfe checkpoint (it has no '" + name + "')");
        return it->second;
      }
      template <typename T>
      T
      single(const std::vector<T> &v, const std::string &name) const
      {
        if (v.size() != 1)
          mismatch("its '" + name + "'");
        return v.front();
      }
    };

    template <typename T>
    std::vector<unsigned int>
    as_counts(const T &values)
    {
      return std::vector<unsigned int>(values.begin(), values.end());
    }
  } // namespace

  void
  Simulator::write_checkpoint() const
  {
    on_writer([&] { write_checkpoint_file(); });
  }

  std::string
  Simulator::model_digest() const
  {
    const auto   &p    = model->particles;
    std::uint64_t hash = io::fnv1a_64(p.position.data(), p.position.size() * sizeof(double));
    hash               = io::fnv1a_64(p.volume.data(), p.volume.size() * sizeof(double), hash);
    char text[17];
    std::snprintf(text, sizeof text, "%016" PRIx64, hash);
    return text;
  }

  void
  Simulator::write_checkpoint_file() const
  {
    const auto &s = snapshot;
    if (s.n_particles == 0)
      return; // a stop before the load protocol: no state to continue
    io::CheckpointData d;
    d.texts["scene"]        = as_text(state_entries(scene.effective_parameters));
    d.texts["model"]        = s.model;
    d.counts["n_particles"] = {s.n_particles};
    d.counts["n_entries"]   = {s.n_entries};
    // the refinements of Coupling/Refinement levels: per refinement its cell count, then the cells
    auto &refined = d.counts["refined cells"];
    for (const auto &round : s.refinements)
      {
        refined.push_back(static_cast<unsigned int>(round.size()));
        for (const auto &id : round)
          {
            const auto binary = id.to_binary<2>();
            refined.insert(refined.end(), binary.begin(), binary.end());
          }
      }
    d.counts["refinements"]       = {static_cast<unsigned int>(s.refinements.size())};
    d.counts["next_stage"]        = {s.next_stage};
    d.counts["iterations"]        = {s.iterations};
    d.counts["linear_iterations"] = {s.linear_iterations};
    d.counts["broken_bonds"]      = {static_cast<unsigned int>(s.broken_bonds)};
    d.counts["n_pieces"]          = {s.n_pieces};
    d.counts["last_frame_step"]   = {s.last_frame_step};
    d.reals["bond_evaluations"]   = {s.bond_evaluations};
    d.reals["dissipated_energy"]  = {s.dissipated_energy};
    d.reals["fracture_work"]      = {s.fracture_work};
    d.reals["displacement"]       = s.displacement;
    d.reals["load"]               = s.load;
    d.reals["solver_state"]       = s.solver_state;
    d.counts["broken_entries"]    = as_counts(s.broken_entries);
    d.reals["kappa"]              = s.kappa;
    d.counts["crack_bonds"]       = as_counts(s.crack_bonds);
    d.texts["history columns"]    = join(s.history.columns);
    auto &rows                    = d.reals["history"];
    for (const auto &row : s.history.rows)
      rows.insert(rows.end(), row.begin(), row.end());
    std::vector<double>      frame_factors;
    std::vector<std::string> frame_files;
    for (const auto &[factor, name] : s.frames)
      {
        frame_factors.push_back(factor);
        frame_files.push_back(name);
      }
    d.reals["frame load factors"]  = frame_factors;
    d.texts["frame files"]         = join(frame_files);
    d.reals["pending damage maps"] = s.pending_maps;
    const auto &i                  = s.switch_indicator;
    d.reals["switch indicator"]    = {i.largest, double(i.cell), i.factor, i.first_factor, double(i.most_cells)};
    const std::string path         = scene.output.directory + "/checkpoint.h5";
    io::write_checkpoint_file(path, checkpoint_format, d);
    pcout << "  checkpoint after step " << s.next_stage << ": " << path << "\n";
  }

  void
  Simulator::read_checkpoint_file()
  {
    const std::string path = restart_folder + "/checkpoint.h5";
    if (!std::filesystem::is_regular_file(path))
      throw InputError("--restart " + restart_folder +
                       ": there is no checkpoint.h5 (a run writes one with Output/Checkpoint every > 0, from its "
                       "first load step on)");
    // every rank reads it (read-only); one that cannot stops all
    io::CheckpointData data;
    std::string        problem;
    try
      {
        data = io::read_checkpoint_file(path, checkpoint_format);
      }
    catch (const InputError &e)
      {
        problem = e.what();
      }
    problem = first_message_over_ranks(problem, communicator);
    if (!problem.empty())
      throw InputError(problem);
    const Items items(data, path);

    // the scene: every entry the state depends on as the checkpoint's run had it
    std::map<std::string, std::string> now;
    for (const auto &[entry, value] : state_entries(scene.effective_parameters))
      now[entry] = value;
    for (const auto &line : lines(items.text("scene")))
      {
        const auto        equal = line.find(" = ");
        const std::string entry = line.substr(0, equal);
        const std::string value = equal == std::string::npos ? "" : line.substr(equal + 3);
        const auto        it    = now.find(entry);
        if (it == now.end() || it->second != value)
          throw InputError("--restart " + restart_folder + ": " + entry + " = " +
                           shown(it == now.end() ? "" : it->second) +
                           ", but the run that wrote its checkpoint.h5 had " + shown(value) +
                           " (a restart continues that run: only " + entries_that_may_change() + " may change)");
      }

    auto &s             = snapshot;
    s                   = Snapshot();
    s.model             = items.text("model");
    s.n_particles       = items.count("n_particles");
    s.n_entries         = items.count("n_entries");
    const auto &refined = items.counts("refined cells");
    std::size_t k       = 0;
    for (unsigned int round = 0; round < items.count("refinements"); ++round)
      {
        if (k >= refined.size() || k + 1 + 4 * std::size_t(refined[k]) > refined.size())
          items.mismatch("its list of refined cells");
        std::vector<dealii::CellId> ids;
        for (unsigned int c = 0; c < refined[k]; ++c)
          {
            dealii::CellId::binary_type binary;
            std::copy_n(refined.begin() + static_cast<std::ptrdiff_t>(k + 1 + 4 * c), 4, binary.begin());
            ids.emplace_back(binary);
          }
        k += 1 + 4 * std::size_t(refined[k]);
        s.refinements.push_back(std::move(ids));
      }
    s.next_stage        = items.count("next_stage");
    s.iterations        = items.count("iterations");
    s.linear_iterations = items.count("linear_iterations");
    s.broken_bonds      = items.count("broken_bonds");
    s.n_pieces          = items.count("n_pieces");
    s.last_frame_step   = items.count("last_frame_step");
    s.bond_evaluations  = items.real("bond_evaluations");
    s.dissipated_energy = items.real("dissipated_energy");
    s.fracture_work     = items.real("fracture_work");
    s.displacement      = items.reals("displacement");
    s.load              = items.reals("load");
    s.solver_state      = items.reals("solver_state");
    s.kappa             = items.reals("kappa");
    const auto &broken  = items.counts("broken_entries");
    s.broken_entries.assign(broken.begin(), broken.end());
    const auto &crack = items.counts("crack_bonds");
    s.crack_bonds.assign(crack.begin(), crack.end());
    s.history.columns = lines(items.text("history columns"));
    const auto &rows  = items.reals("history");
    if (s.history.columns.empty() || rows.size() % s.history.columns.size() != 0)
      items.mismatch("its load history");
    for (std::size_t r = 0; r < rows.size(); r += s.history.columns.size())
      s.history.rows.emplace_back(rows.begin() + static_cast<std::ptrdiff_t>(r),
                                  rows.begin() + static_cast<std::ptrdiff_t>(r + s.history.columns.size()));
    const auto &factors = items.reals("frame load factors");
    const auto  files   = lines(items.text("frame files"));
    if (factors.size() != files.size())
      items.mismatch("its list of frames");
    for (std::size_t f = 0; f < factors.size(); ++f)
      s.frames.emplace_back(factors[f], files[f]);
    s.pending_maps        = items.reals("pending damage maps");
    const auto &indicator = items.reals("switch indicator");
    if (indicator.size() != 5)
      items.mismatch("its switch indicator");
    s.switch_indicator = {indicator[0], static_cast<unsigned int>(indicator[1]), indicator[2], indicator[3],
                          static_cast<unsigned int>(indicator[4])};

    // --stop-after N stops after load step N of the load protocol, on a restart too
    if (stop_after > 0 && stop_after <= s.next_stage)
      throw InputError("command line: --stop-after " + std::to_string(stop_after) + ": the checkpoint in " +
                       restart_folder + " is after step " + std::to_string(s.next_stage) +
                       " already (--stop-after N stops after load step N of the whole load protocol, on a restart "
                       "too)");
  }

  void
  Simulator::replay_refinements(std::vector<std::uint8_t> &pd)
  {
    // before the model: the mesh as the checkpoint's model had it, and with
    // Adaptive its PD cells (the hybrid starts with them)
    const std::string path = restart_folder + "/checkpoint.h5";
    const std::string other =
      path + ": the checkpoint is of another mesh than " + restart_folder + "/parameters.prm builds";
    const std::size_t initial = refinements.size(); // made by the mesh set-up
    for (std::size_t round = 0; round < snapshot.refinements.size(); ++round)
      {
        const auto &ids = snapshot.refinements[round];
        // the first ones the mesh set-up made again (near the pre-cracks)
        if (round < initial)
          {
            if (ids != refinements[round])
              throw InputError(other);
            continue;
          }
        std::set<dealii::CellId> active;
        for (const auto &cell : tria.active_cell_iterators())
          active.insert(cell->id());
        for (const auto &id : ids)
          if (active.count(id) == 0)
            throw InputError(other);
        refine_once(ids);
      }
    if (snapshot.refinements.size() < initial)
      throw InputError(other);
    if (scene.coupling.adaptive)
      {
        // the solver state: the floor, then per cell the factor it became PD at (-1: FE)
        const auto &state = snapshot.solver_state;
        if (state.size() < 1 + tria.n_active_cells())
          throw InputError(path + ": the checkpoint holds another hybrid system");
        pd.resize(tria.n_active_cells());
        for (unsigned int c = 0; c < pd.size(); ++c)
          pd[c] = state[1 + c] >= 0;
      }
    if (refinements.size() > initial)
      pcout << "  restart: " << refinements.size() - initial << " refinements replayed, " << tria.n_active_cells()
            << " cells\n";
  }

  void
  Simulator::restore_checkpoint()
  {
    const std::string path = restart_folder + "/checkpoint.h5";
    if (!model)
      throw InputError("--restart " + restart_folder + ": the scene has no PD model to continue");
    const auto &s     = snapshot;
    auto       &bonds = model->bonds;
    if (s.n_particles != model->particles.size() || s.n_entries != model->family.n_entries() ||
        s.model != model_digest())
      throw InputError(path + ": the checkpoint is of another model than " + restart_folder +
                       "/parameters.prm builds (the mesh file changed?)");
    const auto stages = solvers::LoadProtocolRegistry::create(scene.loading.protocol, scene.loading)->stages();
    if (s.next_stage > stages.size())
      does_not_fit(path, "its load step");
    if (s.displacement.size() != 2 * model->particles.size() || s.load.size() != s.displacement.size())
      does_not_fit(path, "its displacement");
    if (s.kappa.size() != bonds.kappa.size())
      does_not_fit(path, "its bond law");
    for (const auto b : s.broken_entries)
      if (b >= bonds.intact.size())
        does_not_fit(path, "its broken bonds");
    for (const auto b : s.crack_bonds)
      if (b >= bonds.intact.size())
        does_not_fit(path, "its crack");
    if (s.history.columns != history.columns)
      throw InputError(path + ": the checkpoint's load history has other columns than this scene's");

    next_stage               = s.next_stage;
    totals.iterations        = s.iterations;
    totals.linear_iterations = s.linear_iterations;
    totals.bond_evaluations  = s.bond_evaluations;
    last_frame_step          = s.last_frame_step;
    displacement             = s.displacement;
    body->load               = s.load;
    for (const auto b : s.broken_entries)
      pd::break_bond(bonds, b);
    // softening bonds (doc/theory.md §3.2): kappa, and the stiffness it leaves
    bonds.kappa = s.kappa;
    for (std::size_t b = 0; b < s.kappa.size(); ++b)
      if (bonds.intact[b] && s.kappa[b] > 0)
        bonds.stiffness[b] = static_cast<float>(model->law.integrity(b, s.kappa[b]) * bonds.undamaged_stiffness[b]);
    body->crack_bonds       = s.crack_bonds;
    body->broken_bonds      = s.broken_bonds;
    body->dissipated_energy = s.dissipated_energy;
    body->fracture_work     = s.fracture_work;
    body->n_pieces          = s.n_pieces;
    history.rows            = s.history.rows;
    frames                  = s.frames;
    pending_maps            = s.pending_maps;
    switch_indicator        = s.switch_indicator;

    // the solver is made anew (collectively: every rank has read): ADR's
    // force kernel from the bonds as they are now; the hybrid takes its PD
    // cells and state, then its rows lose the broken bonds
    if (hybrid == nullptr)
      solver = make_pd_solver();
    solver->restore_state(s.solver_state);
    if (hybrid != nullptr)
      {
        std::vector<std::size_t> broken;
        for (std::size_t b = 0; b < bonds.intact.size(); ++b)
          if (!bonds.intact[b])
            broken.push_back(b);
        solver->bonds_broken(broken);
      }
    pcout << "  restart: " << history.rows.size() << " states, continuing with step " << next_stage + 1 << "\n";
  }
} // namespace pdfe::simulator
