// Field files, edge profiles and plots of a Simulation.
#include <pdfe/coupling/simulation.h>
#include <pdfe/fe/stress_postprocessor.h>
#include <pdfe/io/files.h>
#include <pdfe/io/tables.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/numerics/data_out.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <ostream>
#include <sstream>

namespace pdfe::coupling
{
  namespace
  {
    /// Writes @p data_out as `stem.vtu` + `stem.pvd`, or `stem.h5` + `stem.xdmf`.
    void
    write_fields(dealii::DataOut<2> &data_out, const std::string &folder,
                 const std::string &stem, const bool hdf5,
                 const std::vector<std::pair<double, std::string>> &series = {})
    {
      const std::string base = folder + "/" + stem;
      // no time stamp: the same run gives the same bytes
      dealii::DataOutBase::VtkFlags flags;
      flags.print_date_and_time = false;
      data_out.set_flags(flags);
      if (!hdf5)
        {
          io::write_atomically(base + ".vtu", [&](std::ostream &out) { data_out.write_vtu(out); });
          io::write_atomically(base + ".pvd", [&](std::ostream &out) {
            dealii::DataOutBase::write_pvd_record(out, series.empty() ?
                                                         std::vector<std::pair<double, std::string>>{{0., stem + ".vtu"}} :
                                                         series);
          });
          return;
        }
      dealii::DataOutBase::DataOutFilter filter(dealii::DataOutBase::DataOutFilterFlags(true, true));
      data_out.write_filtered_data(filter);
      data_out.write_hdf5_parallel(filter, base + ".h5.tmp", MPI_COMM_WORLD);
      if (std::rename((base + ".h5.tmp").c_str(), (base + ".h5").c_str()) != 0)
        throw std::runtime_error("cannot rename '" + base + ".h5.tmp'");
      const auto entry = data_out.create_xdmf_entry(filter, stem + ".h5", 0., MPI_COMM_WORLD);
      data_out.write_xdmf_file({entry}, base + ".xdmf.tmp", MPI_COMM_WORLD);
      if (std::rename((base + ".xdmf.tmp").c_str(), (base + ".xdmf").c_str()) != 0)
        throw std::runtime_error("cannot rename '" + base + ".xdmf.tmp'");
    }

    /// Component @p c of a particle field with @p stride values per particle, in cell order.
    dealii::Vector<double>
    cell_field(const pd::Particles &particles, const std::vector<double> &values,
               const unsigned int stride, const unsigned int c)
    {
      dealii::Vector<double> v(particles.size());
      for (unsigned int i = 0; i < particles.size(); ++i)
        v[particles.cell[i]] = values[stride * i + c];
      return v;
    }

    std::string
    file_name_of(const mesh::BoundarySelector &selector)
    {
      std::string name;
      for (const char c : selector.description())
        name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
      return name;
    }
  } // namespace

  void
  Simulation::output_results() const
  {
    const std::string &folder = scene.output.directory;
    const bool         hdf5   = scene.output.hdf5;

    // the PD mesh: PD particle fields as cell data, PD node averages, the FE
    // field at the particles and at the vertices
    dealii::DataOut<2> pd_out;
    pd_out.attach_triangulation(tria);
    std::vector<dealii::Vector<double>> cell_data;
    const fe::StressPostprocessor       pd_stress(scene.material, "pd_");
    dealii::Vector<double>              fe_nodal;
    if (scene.peridynamics.enabled)
      {
        cell_data.push_back(cell_field(model->particles, displacement, 2, 0));
        pd_out.add_data_vector(cell_data.back(), "pd_u_x", dealii::DataOut<2>::type_cell_data);
        cell_data.push_back(cell_field(model->particles, displacement, 2, 1));
        pd_out.add_data_vector(cell_data.back(), "pd_u_y", dealii::DataOut<2>::type_cell_data);
        cell_data.push_back(cell_field(model->particles, pd::damage(model->family, model->bonds), 1, 0));
        pd_out.add_data_vector(cell_data.back(), "pd_damage", dealii::DataOut<2>::type_cell_data);
        if (vector_averaging)
          {
            pd_out.add_data_vector(vector_averaging->dof_handler(), pd_nodal_displacement,
                                   std::vector<std::string>(2, "pd_nodal_displacement"),
                                   std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
                                     2, dealii::DataComponentInterpretation::component_is_part_of_vector));
            pd_out.add_data_vector(vector_averaging->dof_handler(), pd_nodal_displacement, pd_stress);
            pd_out.add_data_vector(scalar_averaging->dof_handler(), pd_nodal_damage,
                                   "pd_nodal_damage");
          }
        if (!fe_at_particles.empty())
          {
            cell_data.push_back(cell_field(model->particles, fe_at_particles, 2, 0));
            pd_out.add_data_vector(cell_data.back(), "fe_u_x_at_particles", dealii::DataOut<2>::type_cell_data);
            cell_data.push_back(cell_field(model->particles, fe_at_particles, 2, 1));
            pd_out.add_data_vector(cell_data.back(), "fe_u_y_at_particles", dealii::DataOut<2>::type_cell_data);

            // the FE field at the vertices of the PD mesh, in the PD gauge
            const auto &q1 = vector_averaging->dof_handler();
            std::map<unsigned int, std::pair<dealii::Point<2>, std::array<dealii::types::global_dof_index, 2>>> vertex_dofs;
            for (const auto &cell : q1.active_cell_iterators())
              for (const unsigned int v : cell->vertex_indices())
                vertex_dofs[cell->vertex_index(v)] = {cell->vertex(v),
                                                      {cell->vertex_dof_index(v, 0), cell->vertex_dof_index(v, 1)}};
            std::vector<dealii::Point<2>> points;
            for (const auto &[index, entry] : vertex_dofs)
              points.push_back(entry.first);
            const auto values = fe::displacement_at_points(fe_solver->mapping(), fe_solver->dof_handler(),
                                                           fe_solver->solution(), points);
            fe_nodal.reinit(q1.n_dofs());
            unsigned int k = 0;
            for (const auto &[index, entry] : vertex_dofs)
              {
                for (unsigned int c = 0; c < 2; ++c)
                  fe_nodal[entry.second[c]] = values[k][c] - fe_rigid_motion(points[k][0], points[k][1], c);
                ++k;
              }
            pd_out.add_data_vector(q1, fe_nodal, std::vector<std::string>(2, "fe_displacement"),
                                   std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
                                     2, dealii::DataComponentInterpretation::component_is_part_of_vector));
          }
      }
    pd_out.build_patches();
    write_fields(pd_out, folder, "fields", hdf5, frames);

    if (scene.fe_reference.enabled)
      {
        dealii::DataOut<2> fe_out;
        fe_out.attach_dof_handler(fe_solver->dof_handler());
        const fe::StressPostprocessor fe_stress(scene.material, "fe_");
        fe_out.add_data_vector(fe_solver->solution(), std::vector<std::string>(2, "fe_displacement"),
                               dealii::DataOut<2>::type_dof_data,
                               std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
                                 2, dealii::DataComponentInterpretation::component_is_part_of_vector));
        fe_out.add_data_vector(fe_solver->solution(), fe_stress);
        fe_out.build_patches(fe_solver->mapping(), scene.fe_reference.degree,
                             dealii::DataOut<2>::curved_inner_cells);
        write_fields(fe_out, folder, "fe_reference", hdf5);
      }
    if (scene.peridynamics.enabled && vector_averaging)
      output_edge_profiles();
  }

  void
  Simulation::output_edge_profiles() const
  {
    const auto &q1 = vector_averaging->dof_handler();
    for (const auto &selector : scene.output.edge_profiles)
      {
        // the vertices on the edge, ordered along it
        std::map<unsigned int, std::pair<dealii::Point<2>, std::array<double, 2>>> vertices;
        for (const auto &[cell, f] : selector.select(tria))
          for (const unsigned int v : cell->face(f)->vertex_indices())
            {
              const dealii::DoFHandler<2>::active_cell_iterator dof_cell(&tria, cell->level(),
                                                                         cell->index(), &q1);
              std::array<double, 2> u;
              for (unsigned int c = 0; c < 2; ++c)
                u[c] = pd_nodal_displacement[dof_cell->face(f)->vertex_dof_index(v, c)];
              vertices[cell->face(f)->vertex_index(v)] = {cell->face(f)->vertex(v), u};
            }
        dealii::Point<2> low(1e300, 1e300), high(-1e300, -1e300);
        for (const auto &[index, value] : vertices)
          for (unsigned int d = 0; d < 2; ++d)
            {
              low[d]  = std::min(low[d], value.first[d]);
              high[d] = std::max(high[d], value.first[d]);
            }
        const unsigned int along = high[0] - low[0] >= high[1] - low[1] ? 0 : 1;

        std::vector<dealii::Point<2>> points;
        io::Table                     table;
        table.columns = {along == 0 ? "x" : "y", "x", "y", "pd_u_x", "pd_u_y"};
        for (const auto &[index, value] : vertices)
          {
            points.push_back(value.first);
            table.rows.push_back({value.first[along], value.first[0], value.first[1],
                                  value.second[0], value.second[1]});
          }
        if (scene.fe_reference.enabled)
          {
            table.columns.insert(table.columns.end(), {"fe_u_x", "fe_u_y"});
            const auto fe_values = fe::displacement_at_points(fe_solver->mapping(),
                                                              fe_solver->dof_handler(),
                                                              fe_solver->solution(), points);
            for (std::size_t k = 0; k < points.size(); ++k)
              for (unsigned int c = 0; c < 2; ++c)
                table.rows[k].push_back(fe_values[k][c] - fe_rigid_motion(points[k][0], points[k][1], c));
          }
        std::sort(table.rows.begin(), table.rows.end());
        const std::string stem = scene.output.directory + "/profile_" + file_name_of(selector);
        table.write_csv(stem + ".csv");
        if (!scene.output.plots)
          continue;
        std::vector<io::Curve> curves = {{1, 4, "PD u_x", "linespoints"}, {1, 5, "PD u_y", "linespoints"}};
        if (scene.fe_reference.enabled)
          curves.insert(curves.end(), {{1, 6, "FE u_x", "lines"}, {1, 7, "FE u_y", "lines"}});
        const std::string why = io::plot_csv(stem + ".csv", stem + ".png",
                                             "displacement along " + selector.description(),
                                             std::string(along == 0 ? "x" : "y") + " [m]",
                                             "displacement [m]", curves);
        if (!why.empty())
          log << "  (no plot: " << why << ")\n";
      }
  }

  void
  Simulation::write_frame(const bool last)
  {
    const State &s       = history.back();
    const auto  &out_dir = scene.output.directory;
    io::create_directory(out_dir);
    const bool due = last || (scene.output.frame_interval > 0 && s.step % scene.output.frame_interval == 0);
    const auto damage = pd::damage(model->family, model->bonds);
    if (due && s.step != last_frame_step)
      {
        // the frames of the time series (over the load factor): PD fields as cell data
        io::create_directory(out_dir + "/frames");
        dealii::DataOut<2> out;
        out.attach_triangulation(tria);
        const auto ux = cell_field(model->particles, displacement, 2, 0);
        const auto uy = cell_field(model->particles, displacement, 2, 1);
        const auto d  = cell_field(model->particles, damage, 1, 0);
        out.add_data_vector(ux, "pd_u_x", dealii::DataOut<2>::type_cell_data);
        out.add_data_vector(uy, "pd_u_y", dealii::DataOut<2>::type_cell_data);
        out.add_data_vector(d, "pd_damage", dealii::DataOut<2>::type_cell_data);
        out.build_patches();
        char name[32];
        std::snprintf(name, sizeof(name), "frames/fields_%05u.vtu", s.step);
        dealii::DataOutBase::VtkFlags flags;
        flags.print_date_and_time = false;
        out.set_flags(flags);
        io::write_atomically(out_dir + "/" + name, [&](std::ostream &o) { out.write_vtu(o); });
        frames.emplace_back(s.load_factor, name);
        last_frame_step = s.step;
      }

    // damage maps: the first state at or past each requested load factor, and the last
    std::vector<std::string> tags;
    while (!pending_maps.empty() && s.load_factor >= pending_maps.front() * (1 - 1e-12))
      {
        tags.push_back("f" + scene::to_text(pending_maps.front()));
        pending_maps.erase(pending_maps.begin());
      }
    if (last)
      tags.push_back("final");
    if (!scene.fracture.enabled || !scene.output.plots)
      return;
    for (const auto &tag : tags)
      {
        io::Table table;
        table.columns = {"x", "y", "damage"};
        const auto &x = model->particles.position;
        for (unsigned int i = 0; i < model->particles.size(); ++i)
          table.rows.push_back({x[2 * i], x[2 * i + 1], damage[i]});
        const std::string stem = out_dir + "/damage_map_" + tag;
        table.write_csv(stem + ".csv");
        std::ostringstream title;
        title << "damage, load factor " << s.load_factor << " (" << s.broken_bonds << " bonds broken)";
        const std::string why = io::plot_map(stem + ".csv", stem + ".png", title.str(), "damage", 1);
        if (!why.empty())
          log << "  (no damage map: " << why << ")\n";
      }
  }

  void
  Simulation::write_protocol_outputs()
  {
    const auto &out_dir = scene.output.directory;
    io::Table   table;
    table.columns = {"step", "load_factor", "iterations", "broken_bonds", "dissipated_energy", "max_damage",
                     "strain", "stress", "pieces", "tip_x", "tip_y", "crack_deviation"};
    for (const auto &s : history)
      table.rows.push_back({double(s.step), s.load_factor, double(s.iterations), double(s.broken_bonds),
                            s.dissipated_energy, s.max_damage, s.strain, s.stress, double(s.pieces), s.tip_x,
                            s.tip_y, s.crack_deviation});
    table.write_csv(out_dir + "/load_steps.csv");

    // the crack path: the particles with D >= 1/2
    const auto damage = pd::damage(model->family, model->bonds);
    io::Table  path;
    path.columns = {"x", "y", "damage"};
    const auto &x = model->particles.position;
    for (unsigned int i = 0; i < model->particles.size(); ++i)
      if (damage[i] >= 0.5)
        path.rows.push_back({x[2 * i], x[2 * i + 1], damage[i]});
    std::sort(path.rows.begin(), path.rows.end());
    path.write_csv(out_dir + "/crack_path.csv");
    if (!scene.output.plots)
      return;
    const std::string why =
      io::plot_csv(out_dir + "/load_steps.csv", out_dir + "/stress_strain.png", "macroscopic stress-strain (27)-(28)",
                   "strain 2 Delta / L [-]", "stress [Pa]", {{7, 8, "PD", "linespoints"}});
    if (!why.empty())
      log << "  (no stress-strain plot: " << why << ")\n";
    if (scene.fracture.enabled)
      io::plot_csv(out_dir + "/load_steps.csv", out_dir + "/crack_tip.png", "crack-tip trajectory", "x [m]",
                   "y [m]", {{10, 11, "tip (D >= 1/2, farthest from the crack origin)", "linespoints"}});
  }
} // namespace pdfe::coupling
