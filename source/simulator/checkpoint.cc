// Checkpoint and restart: the state after a completed load stage in
// checkpoint.h5 (HDF5), continued by `pdfe --restart FOLDER` to the same
// fields, history and summary as an uninterrupted run. The model itself is
// not stored: it is rebuilt from parameters.prm, which gives the same
// particles, bonds and stiffnesses; the checkpoint holds what the load
// history changed (the broken bonds, the displacement, the load that debris
// lost, the counters and the history).
#include <pdfe/base/exceptions.h>
#include <pdfe/base/messages.h>
#include <pdfe/simulator/simulator.h>

#include <deal.II/base/hdf5.h>
#include <deal.II/base/mpi.h>

#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

namespace pdfe::simulator
{
  namespace
  {
    /// The format of checkpoint.h5; a file of another version is refused.
    constexpr int checkpoint_version = 4;

    template <typename T>
    void
    write_vector(dealii::HDF5::File &file, const std::string &name, const std::vector<T> &v)
    {
      file.set_attribute(name + " size", static_cast<unsigned int>(v.size()));
      if (!v.empty())
        file.write_dataset(name, v);
    }

    template <typename T>
    std::vector<T>
    read_vector(const dealii::HDF5::File &file, const std::string &name)
    {
      if (file.get_attribute<unsigned int>(name + " size") == 0)
        return {};
      return file.open_dataset(name).read<std::vector<T>>();
    }

    std::string
    join(const std::vector<std::string> &parts)
    {
      std::string s;
      for (const auto &p : parts)
        s += (s.empty() ? "" : "\n") + p;
      return s;
    }

    /**
     * @p read on the checkpoint @p path; what it throws, or a file HDF5
     * cannot read, as an InputError once the file is closed (deal.II aborts
     * the program when an open HDF5 file is destroyed by an exception).
     */
    template <typename Read>
    void
    with_checkpoint(const std::string &path, const Read &read, const MPI_Comm communicator)
    {
      std::string        problem;
      const unsigned int ranks = dealii::Utilities::MPI::n_mpi_processes(communicator);
      const unsigned int rank  = dealii::Utilities::MPI::this_mpi_process(communicator);
      // deal.II opens an HDF5 file to read and write, which HDF5 locks: the ranks one after another
      for (unsigned int r = 0; r < ranks; ++r)
        {
          if (r == rank)
            try
              {
                const dealii::HDF5::File file(path, dealii::HDF5::File::FileAccessMode::open);
                try
                  {
                    read(file);
                  }
                catch (const InputError &e)
                  {
                    problem = e.what();
                  }
                catch (const std::exception &)
                  {
                    problem = path + ": not a readable pdfe checkpoint";
                  }
              }
            catch (const std::exception &)
              {
                problem = path + ": not a readable pdfe checkpoint";
              }
          if (ranks > 1)
            MPI_Barrier(communicator);
        }
      // a checkpoint one rank cannot read stops all
      problem = first_message_over_ranks(problem, communicator);
      if (!problem.empty())
        throw InputError(problem);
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
  } // namespace

  void
  Simulator::write_checkpoint() const
  {
    on_writer([&] { write_checkpoint_file(); });
  }

  void
  Simulator::write_checkpoint_file() const
  {
    const auto       &s    = snapshot;
    const std::string path = scene.output.directory + "/checkpoint.h5";
    {
      dealii::HDF5::File file(path + ".tmp", dealii::HDF5::File::FileAccessMode::create);
      file.set_attribute("version", checkpoint_version);
      file.set_attribute("n_particles", s.n_particles);
      file.set_attribute("n_entries", s.n_entries);
      // the refinements of Coupling/Refinement levels: per refinement its cell count, then the cells
      std::vector<unsigned int> refined;
      for (unsigned int k = 0; k < s.n_refinements; ++k)
        {
          refined.push_back(static_cast<unsigned int>(refinements[k].size()));
          for (const auto &id : refinements[k])
            {
              const auto binary = id.to_binary<2>();
              refined.insert(refined.end(), binary.begin(), binary.end());
            }
        }
      file.set_attribute("refinements", s.n_refinements);
      write_vector(file, "refined cells", refined);
      file.set_attribute("next_stage", s.next_stage);
      file.set_attribute("iterations", s.iterations);
      file.set_attribute("linear_iterations", s.linear_iterations);
      file.set_attribute("bond_evaluations", s.bond_evaluations);
      file.set_attribute("broken_bonds", static_cast<unsigned int>(s.broken_bonds));
      file.set_attribute("dissipated_energy", s.dissipated_energy);
      file.set_attribute("fracture_work", s.fracture_work);
      file.set_attribute("n_pieces", s.n_pieces);
      file.set_attribute("last_frame_step", s.last_frame_step);
      write_vector(file, "displacement", s.displacement);
      write_vector(file, "load", s.load);
      write_vector(file, "solver_state", s.solver_state);
      write_vector(file, "broken_entries", std::vector<unsigned int>(s.broken_entries.begin(), s.broken_entries.end()));
      write_vector(file, "kappa", s.kappa);
      write_vector(file, "crack_bonds", std::vector<unsigned int>(s.crack_bonds.begin(), s.crack_bonds.end()));
      file.set_attribute("history columns", join(s.history.columns));
      std::vector<double> rows;
      for (const auto &row : s.history.rows)
        rows.insert(rows.end(), row.begin(), row.end());
      write_vector(file, "history", rows);
      std::vector<double>      frame_factors;
      std::vector<std::string> frame_files;
      for (const auto &[factor, name] : s.frames)
        {
          frame_factors.push_back(factor);
          frame_files.push_back(name);
        }
      write_vector(file, "frame load factors", frame_factors);
      file.set_attribute("frame files", join(frame_files));
      write_vector(file, "pending damage maps", s.pending_maps);
      const auto &i = s.switch_indicator;
      write_vector(file, "switch indicator",
                   std::vector<double>{i.largest, double(i.cell), i.factor, i.first_factor, double(i.most_cells)});
    }
    if (std::rename((path + ".tmp").c_str(), path.c_str()) != 0)
      throw std::runtime_error("cannot rename '" + path + ".tmp'");
    pcout << "  checkpoint after step " << s.next_stage << ": " << path << "\n";
  }

  void
  Simulator::replay_refinements(std::vector<std::uint8_t> &pd)
  {
    // before the model: the mesh as the checkpoint's model had it, and with
    // Adaptive its PD cells (the hybrid starts with them)
    const std::string path    = restart_folder + "/checkpoint.h5";
    const std::size_t initial = refinements.size(); // made by the mesh set-up
    if (!std::filesystem::is_regular_file(path))
      return; // read_checkpoint() says so
    with_checkpoint(
      path,
      [&](const dealii::HDF5::File &file) {
        if (file.get_attribute<int>("version") != checkpoint_version)
          throw InputError(path + ": a checkpoint of another pdfe version");
        const auto  n       = file.get_attribute<unsigned int>("refinements");
        const auto  refined = read_vector<unsigned int>(file, "refined cells");
        std::size_t k       = 0;
        for (unsigned int round = 0; round < n; ++round)
          {
            if (k >= refined.size() || k + 1 + 4 * std::size_t(refined[k]) > refined.size())
              throw InputError(path + ": not a readable pdfe checkpoint");
            std::vector<dealii::CellId> ids;
            for (unsigned int c = 0; c < refined[k]; ++c)
              {
                dealii::CellId::binary_type binary;
                std::copy_n(refined.begin() + static_cast<std::ptrdiff_t>(k + 1 + 4 * c), 4, binary.begin());
                ids.emplace_back(binary);
              }
            k += 1 + 4 * std::size_t(refined[k]);
            // the first ones the mesh set-up made again (near the pre-cracks)
            if (round < refinements.size())
              {
                if (ids != refinements[round])
                  throw InputError(path + ": the checkpoint is of another mesh than " + restart_folder +
                                   "/parameters.prm builds");
                continue;
              }
            std::set<dealii::CellId> active;
            for (const auto &cell : tria.active_cell_iterators())
              active.insert(cell->id());
            for (const auto &id : ids)
              if (active.count(id) == 0)
                throw InputError(path + ": the checkpoint is of another mesh than " + restart_folder +
                                 "/parameters.prm builds");
            refine_once(ids);
          }
        if (scene.coupling.adaptive)
          {
            // the solver state: the floor, then per cell the factor it became PD at (-1: FE)
            const auto state = read_vector<double>(file, "solver_state");
            if (state.size() < 1 + tria.n_active_cells())
              throw InputError(path + ": the checkpoint holds another hybrid system");
            pd.resize(tria.n_active_cells());
            for (unsigned int c = 0; c < pd.size(); ++c)
              pd[c] = state[1 + c] >= 0;
          }
      },
      communicator);
    if (refinements.size() > initial)
      pcout << "  restart: " << refinements.size() - initial << " refinements replayed, " << tria.n_active_cells()
            << " cells\n";
  }

  void
  Simulator::read_checkpoint()
  {
    const std::string path = restart_folder + "/checkpoint.h5";
    if (!std::filesystem::is_regular_file(path))
      throw InputError("--restart " + restart_folder +
                       ": there is no checkpoint.h5 (the run needs "
                       "Output/Checkpoint every > 0)");
    if (!model)
      throw InputError("--restart " + restart_folder + ": the scene has no PD model to continue");
    std::vector<double> solver_state;
    with_checkpoint(
      path,
      [&](const dealii::HDF5::File &file) {
        if (file.get_attribute<int>("version") != checkpoint_version)
          throw InputError(path + ": a checkpoint of another pdfe version");
        if (file.get_attribute<unsigned int>("n_particles") != model->particles.size() ||
            file.get_attribute<unsigned int>("n_entries") != model->family.n_entries())
          throw InputError(path + ": the checkpoint is of another model than " + restart_folder +
                           "/parameters.prm builds (a changed mesh or horizon)");
        next_stage               = file.get_attribute<unsigned int>("next_stage");
        totals.iterations        = file.get_attribute<unsigned int>("iterations");
        totals.linear_iterations = file.get_attribute<unsigned int>("linear_iterations");
        totals.bond_evaluations  = file.get_attribute<double>("bond_evaluations");
        last_frame_step          = file.get_attribute<unsigned int>("last_frame_step");
        displacement             = read_vector<double>(file, "displacement");
        body->load               = read_vector<double>(file, "load");
        for (const unsigned int b : read_vector<unsigned int>(file, "broken_entries"))
          pd::break_bond(model->bonds, b);
        // softening bonds (doc/theory.md §3.2): kappa, and the stiffness it leaves
        auto &bonds = model->bonds;
        if (const auto kappa = read_vector<double>(file, "kappa"); kappa.size() != bonds.kappa.size())
          throw InputError(path + ": the checkpoint is of another bond law than " + restart_folder +
                           "/parameters.prm sets");
        else if (!kappa.empty())
          {
            bonds.kappa = kappa;
            for (std::size_t b = 0; b < kappa.size(); ++b)
              if (bonds.intact[b] && kappa[b] > 0)
                bonds.stiffness[b] =
                  static_cast<float>(model->law.integrity(b, kappa[b]) * bonds.undamaged_stiffness[b]);
          }
        const auto crack = read_vector<unsigned int>(file, "crack_bonds");
        body->crack_bonds.assign(crack.begin(), crack.end());
        body->broken_bonds      = file.get_attribute<unsigned int>("broken_bonds");
        body->dissipated_energy = file.get_attribute<double>("dissipated_energy");
        body->fracture_work     = file.get_attribute<double>("fracture_work");
        body->n_pieces          = file.get_attribute<unsigned int>("n_pieces");
        const auto columns      = lines(file.get_attribute<std::string>("history columns"));
        if (columns != history.columns)
          throw InputError(path + ": the checkpoint's load history has other columns than this scene's");
        const auto rows = read_vector<double>(file, "history");
        history.rows.clear();
        for (std::size_t k = 0; k + columns.size() <= rows.size(); k += columns.size())
          history.rows.emplace_back(rows.begin() + k, rows.begin() + k + columns.size());
        const auto factors = read_vector<double>(file, "frame load factors");
        const auto files   = lines(file.get_attribute<std::string>("frame files"));
        frames.clear();
        for (std::size_t k = 0; k < factors.size() && k < files.size(); ++k)
          frames.emplace_back(factors[k], files[k]);
        pending_maps         = read_vector<double>(file, "pending damage maps");
        const auto indicator = read_vector<double>(file, "switch indicator");
        if (indicator.size() != 5)
          throw InputError(path + ": not a readable pdfe checkpoint");
        switch_indicator = {indicator[0], static_cast<unsigned int>(indicator[1]), indicator[2], indicator[3],
                            static_cast<unsigned int>(indicator[4])};
        solver_state     = read_vector<double>(file, "solver_state");
      },
      communicator);
    // the solver is made anew (collectively: after the ranks have read):
    // ADR's force kernel from the bonds as they are now; the hybrid takes its
    // PD cells and state, then its rows lose the broken bonds
    if (hybrid == nullptr)
      solver = make_pd_solver();
    solver->restore_state(solver_state);
    if (hybrid != nullptr)
      {
        std::vector<std::size_t> broken;
        for (std::size_t b = 0; b < model->bonds.intact.size(); ++b)
          if (!model->bonds.intact[b])
            broken.push_back(b);
        solver->bonds_broken(broken);
      }
    if (displacement.size() != 2 * model->particles.size() || body->load.size() != displacement.size())
      throw InputError(path + ": the checkpoint's fields do not match the model");
    pcout << "  restart: " << history.rows.size() << " states, continuing with step " << next_stage + 1 << "\n";
  }
} // namespace pdfe::simulator
