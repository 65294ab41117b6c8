// probe_mesh N R: the deal.II objects a pdfe run keeps for the whole run (an
// N x N mesh, as R global refinements of an (N / 2^R)^2 one), measured
// as VmRSS growth (after malloc_trim) and memory_consumption().
#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/grid/cell_id.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/numerics/data_out.h>
#include <deal.II/lac/vector.h>
#include <malloc.h>
#include <cstdio>
#include <deque>
#include <fstream>
#include <set>
#include <string>

static double
rss_mib()
{
  malloc_trim(0);
  std::ifstream in("/proc/self/status");
  std::string   line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0)
      return std::stod(line.substr(6)) / 1024;
  return 0;
}

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const unsigned int                       side        = argc > 1 ? std::stoi(argv[1]) : 1000;
  const unsigned int                       refinements = argc > 2 ? std::stoi(argv[2]) : 0;
  const unsigned int                       coarse      = side >> refinements;
  double                                   r0          = rss_mib();
  std::printf("sizeof(CellId) = %zu\n", sizeof(dealii::CellId));
  dealii::Triangulation<2> tria;
  dealii::GridGenerator::subdivided_hyper_rectangle(tria, {coarse, coarse}, dealii::Point<2>(0, 0),
                                                    dealii::Point<2>(1, 1), true);
  double r_coarse = rss_mib();
  tria.refine_global(refinements);
  dealii::GridTools::distort_random(0.25, tria, true, 1);
  for (const auto &cell : tria.cell_iterators())
    {
      cell->set_manifold_id(dealii::numbers::flat_manifold_id);
      for (const auto f : cell->face_indices())
        if (!cell->face(f)->at_boundary())
          cell->face(f)->set_manifold_id(dealii::numbers::flat_manifold_id);
    }
  double       r1 = rss_mib();
  const double n  = tria.n_active_cells();
  std::printf("cells %.0f (all levels %u), vertices %u\n", n, tria.n_cells(), tria.n_vertices());
  std::printf(
    "Triangulation: RSS %.1f MiB (%.0f B/cell; after the coarse mesh %.0f B/cell), memory_consumption %.0f B/cell\n",
    r1 - r0, (r1 - r0) * 1048576 / n, (r_coarse - r0) * 1048576 / n, tria.memory_consumption() / n);

  std::set<dealii::CellId> ids;
  for (const auto &cell : tria.active_cell_iterators())
    ids.insert(cell->id());
  double r2 = rss_mib();
  std::printf("std::set<CellId> of the active cells: RSS %.0f B/cell\n", (r2 - r1) * 1048576 / n);

  for (unsigned int nc : {2u, 1u})
    {
      double a    = rss_mib();
      auto  *fe   = new dealii::FESystem<2>(dealii::FE_Q<2>(1), nc);
      auto  *dofs = new dealii::DoFHandler<2>(tria);
      dofs->distribute_dofs(*fe);
      dealii::AffineConstraints<double> hanging;
      dealii::DoFTools::make_hanging_node_constraints(*dofs, hanging);
      hanging.close();
      double b = rss_mib();
      std::printf("NodeAveraging(%u components): DoFHandler RSS %.0f B/cell, memory_consumption %.0f B/cell\n", nc,
                  (b - a) * 1048576 / n, dofs->memory_consumption() / n);
      // keep them, as the simulator does
    }
  double r3 = rss_mib();
  {
    // the frame/fields DataOut: 3 cell fields on the triangulation (as add_particle_fields) + nodal later
    dealii::DataOut<2> out;
    out.attach_triangulation(tria);
    std::deque<dealii::Vector<double>> storage;
    for (const char *name : {"pd_u_x", "pd_u_y", "pd_damage"})
      {
        storage.emplace_back(tria.n_active_cells());
        out.add_data_vector(storage.back(), name, dealii::DataOut<2>::type_cell_data);
      }
    out.build_patches();
    double r4 = rss_mib();
    std::printf("DataOut with 3 cell fields, after build_patches: RSS %.0f B/cell\n", (r4 - r3) * 1048576 / n);
    std::ofstream                 o("/tmp/probe_mesh_out.vtu");
    dealii::DataOutBase::VtkFlags flags;
    flags.print_date_and_time = false;
    flags.compression_level   = dealii::DataOutBase::VtkFlags::best_speed;
    out.set_flags(flags);
    out.write_vtu(o);
  }
  return 0;
}
