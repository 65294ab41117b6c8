// What a matrix-free FE reference would start from (issue 15, step 6): one
// application of the Q2 plane-stress operator on the B1 FE mesh (levels 3-6,
// hanging nodes), as the assembled Epetra matrix that CG + AMG uses against
// deal.II's MatrixFree (sum factorisation, vectorised over cells, threads),
// the same operator: the two results are compared. Also the set-up of each.
//
// Sample run (after `make build`):
//   build/benchmarks/pdfe_fe_matrix_free_vmult            # levels 3,4,5,6
//   build/benchmarks/pdfe_fe_matrix_free_vmult 5 --threads 1
#include <pdfe/base/timing.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/fe/mesh_copy.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/scene/scene.h>

#include <deal.II/base/mpi.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/mapping_q_cache.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>
// GCC 12 sees potential null dereferences in the inlined code of deal.II's
// matrix-free headers and AlignedVector: false positives in the library
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wnull-dereference"
#include <deal.II/lac/la_parallel_vector.h>
#include <deal.II/matrix_free/fe_evaluation.h>
#include <deal.II/matrix_free/matrix_free.h>
#include <deal.II/matrix_free/tools.h>
#pragma GCC diagnostic pop

#include <cstdio>
#include <string>
#include <vector>

using namespace dealii;
using namespace pdfe;

namespace
{
  using Evaluation = FEEvaluation<2, 2, 3, 2, double>; // Q2, 3 x 3 Gauss points, (u_x, u_y)

  /// sigma(eps(u)) t at each quadrature point: the plane-stress operator of doc/theory.md §7.
  void
  apply_cell(Evaluation &phi, const scene::Material &material)
  {
    phi.evaluate(EvaluationFlags::gradients);
    for (unsigned int q = 0; q < phi.n_q_points; ++q)
      {
        const auto eps = phi.get_symmetric_gradient(q);
        phi.submit_symmetric_gradient((material.lame_lambda() * trace(eps) * unit_symmetric_tensor<2>() +
                                       2 * material.lame_mu() * eps) *
                                        material.thickness,
                                      q);
      }
    phi.integrate(EvaluationFlags::gradients);
  }

  /// Milliseconds per call of @p f, over enough calls for 0.5 s.
  template <typename F>
  double
  ms_per_call(const F &f)
  {
    f(); // first touch
    unsigned int n     = 0;
    const auto   start = Clock::now();
    while (seconds_since(start) < 0.5)
      {
        f();
        ++n;
      }
    return 1e3 * seconds_since(start) / n;
  }
} // namespace

int
main(int argc, char **argv)
{
  Utilities::MPI::MPI_InitFinalize mpi(argc, argv);
  std::vector<unsigned int>        levels;
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--threads" && i + 1 < argc)
      MultithreadInfo::set_thread_limit(std::stoi(argv[++i]));
    else
      levels.push_back(std::stoi(argv[i]));
  if (levels.empty())
    levels = {3, 4, 5, 6};
  std::printf("%u threads\n| level | DoFs | Epetra set-up [s] | Epetra vmult [ms] | matrix-free set-up [s] | "
              "matrix-free vmult [ms] | ratio | relative difference |\n|---|---|---|---|---|---|---|---|\n",
              MultithreadInfo::n_threads());
  for (const unsigned int level : levels)
    {
      // the FE mesh of benchmarks/fe_reference/run.sh at this level
      const auto scene =
        scene::read_scene(std::string(PDFE_SOURCE_DIR) + "/benchmarks/b1_plate_hole_elastic/b1_locally_refined.prm",
                          {"Mesh/Global refinements=" + std::to_string(level - 1)}, "");
      Triangulation<2> mesh, tria;
      mesh::build(scene.mesh, mesh);
      fe::copy_mesh(mesh, tria);
      tria.refine_global(scene.fe_reference.refinements);
      MappingQCache<2> mapping(2);
      mapping.initialize(MappingQ<2>(2), tria);
      const FESystem<2> fe(FE_Q<2>(2), 2);
      DoFHandler<2>     dofs(tria);
      dofs.distribute_dofs(fe);
      AffineConstraints<double> constraints;
      DoFTools::make_hanging_node_constraints(dofs, constraints);
      constraints.close();

      auto                                           start = Clock::now();
      MatrixFree<2, double>                          matrix_free;
      typename MatrixFree<2, double>::AdditionalData data;
      data.mapping_update_flags = update_gradients | update_JxW_values;
      matrix_free.reinit(mapping, dofs, constraints, QGauss<1>(3), data);
      const double matrix_free_setup = seconds_since(start);

      const auto cell_operator = [&](Evaluation &phi) { apply_cell(phi, scene.material); };
      start                    = Clock::now();
      DynamicSparsityPattern sparsity(dofs.n_dofs());
      DoFTools::make_sparsity_pattern(dofs, sparsity, constraints, false);
      const IndexSet                 all = complete_index_set(dofs.n_dofs());
      TrilinosWrappers::SparseMatrix matrix;
      matrix.reinit(all, all, sparsity, MPI_COMM_SELF);
      MatrixFreeTools::compute_matrix<2, 2, 3, 2, double, VectorizedArray<double>>(matrix_free, constraints, matrix,
                                                                                   cell_operator);
      const double epetra_setup = seconds_since(start);

      using VectorType = LinearAlgebra::distributed::Vector<double>;
      VectorType x, y;
      matrix_free.initialize_dof_vector(x);
      matrix_free.initialize_dof_vector(y);
      for (unsigned int i = 0; i < x.size(); ++i)
        x[i] = std::sin(0.37 * i);
      constraints.set_zero(x);
      const auto matrix_free_vmult = [&]() {
        matrix_free.cell_loop<VectorType, VectorType>(
          [&](const MatrixFree<2, double> &mf, VectorType &dst, const VectorType &src,
              const std::pair<unsigned int, unsigned int> &cells) {
            Evaluation phi(mf);
            for (unsigned int cell = cells.first; cell < cells.second; ++cell)
              {
                phi.reinit(cell);
                phi.read_dof_values(src);
                cell_operator(phi);
                phi.distribute_local_to_global(dst);
              }
          },
          y, x, true);
      };
      TrilinosWrappers::MPI::Vector ex(all, MPI_COMM_SELF), ey(all, MPI_COMM_SELF);
      for (unsigned int i = 0; i < x.size(); ++i)
        ex[i] = x[i];
      const double mf_ms     = ms_per_call(matrix_free_vmult);
      const double epetra_ms = ms_per_call([&]() { matrix.vmult(ey, ex); });

      // the same operator: compare away from the constrained rows
      double difference = 0, norm = 0;
      for (unsigned int i = 0; i < x.size(); ++i)
        if (!constraints.is_constrained(i))
          {
            difference += (y[i] - ey[i]) * (y[i] - ey[i]);
            norm += ey[i] * ey[i];
          }
      std::printf("| %u | %u | %.2f | %.2f | %.2f | %.2f | %.1f | %.1e |\n", level, dofs.n_dofs(), epetra_setup,
                  epetra_ms, matrix_free_setup, mf_ms, epetra_ms / mf_ms, std::sqrt(difference / norm));
      std::fflush(stdout);
    }
}
