/*
 * step-1: peridynamics against finite elements on a plate with a hole,
 * through pdfe's library (examples/step-1/README.md).
 *
 * A square plate of side 50 mm with a hole of radius 5 mm, pulled by
 * 30 MPa on its top and bottom edges and held by nothing (pure traction):
 * the paper's first benchmark (B1) on its mesh refined three times.
 * The program
 *   1. builds the quad mesh with deal.II,
 *   2. builds the PD model on its cell barycentres (particles, families,
 *      bonds with Huang's micromodulus, the body force of the tractions),
 *   3. relaxes it by adaptive dynamic relaxation,
 *   4. solves the same plate by FE (Q2 on the mesh refined once),
 *   5. evaluates the FE displacement at the particles, and
 *   6. prints the relative L2 difference of the two displacements.
 * Under mpirun, ADR and the FE solve run over the ranks, and the figures
 * are those of one rank (ADR's to the last bit, FE's to its tolerance).
 */
#include <pdfe/base/parallel.h>
#include <pdfe/coupling/field_transfer.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/model.h>
#include <pdfe/solvers/adr.h>

#include <deal.II/base/mpi.h>
#include <deal.II/grid/tria.h>

#include <iostream>
#include <sstream>

int
main(int argc, char **argv)
{
  using namespace pdfe;
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const MPI_Comm                           world = MPI_COMM_WORLD;
  const unsigned int                       ranks = dealii::Utilities::MPI::n_mpi_processes(world);
  const bool                               first = dealii::Utilities::MPI::this_mpi_process(world) == 0;
  std::ostringstream                       quiet; // what the other ranks print
  std::ostream                            &out = first ? std::cout : quiet;

  // pdfe throws InputError (a bad value, named with where it came from),
  // NumericalFailure and, from deal.II and Trilinos, std::exception
  try
    {
      // 1. The mesh: pdfe's plate with a hole (the default of mesh::Parameters:
      //    a square of half width 25 mm, a hole of radius 5 mm, a finer band
      //    across the hole), here refined three times.
      mesh::Parameters mesh_parameters;
      mesh_parameters.global_refinements = 3;
      dealii::Triangulation<2> mesh;
      mesh::build(mesh_parameters, mesh);
      out << "mesh: " << mesh.n_active_cells() << " cells\n";

      // 2. The PD model: material, PD parameters and loads are plain structs,
      //    the same that a scene file fills in.
      scene::Material material;
      material.youngs_modulus = 30e9;
      material.poissons_ratio = 1. / 3.; // the value that bond-based PD models in plane stress
      material.thickness      = 1e-3;
      pd::Parameters peridynamics;            // m = 3, Huang's micromodulus, the paper's partial volumes
      peridynamics.correction     = "tensor"; // each particle's elastic tensor the continuum's (theory §10)
      peridynamics.horizon_origin = "step-1";
      pd::FractureParameters fracture;
      fracture.enabled = false;
      scene::Loads loads;
      for (const char *edge : {"y=min", "y=max"})
        {
          scene::TractionLoad traction;
          traction.boundary      = mesh::BoundarySelector::parse(edge, "step-1");
          traction.normal_stress = 30e6;
          traction.where         = std::string("step-1, ") + edge;
          loads.tractions.push_back(traction);
        }
      const pd::Model model(mesh, material, peridynamics, fracture, loads, out);
      out << "PD: " << model.particles.size() << " particles, " << model.family.neighbours.size()
          << " family entries, horizon " << model.family.horizon << " m\n";

      // 3. ADR, on every rank's range of particles; the result is whole on every rank.
      solvers::Parameters adr_parameters;
      adr_parameters.tolerance = 1e-8;
      solvers::AdrSolver    adr(model, adr_parameters,
                                pd::Ranges::aligned(model.particles.size(), ranks, parallel::reduction_block), world);
      std::vector<double>   u(2 * model.particles.size(), 0.);
      const solvers::Result relaxed = adr.solve(model.body_force, {}, loads.pure_traction(), u, nullptr);
      out << "ADR: " << (relaxed.converged ? "converged" : "NOT converged") << " in " << relaxed.iterations
          << " iterations\n";

      // 4. The FE reference on the same mesh.
      fe::Parameters       fe_parameters; // Q2 on the mesh refined once, CG + AMG to 1e-10
      fe::ElasticitySolver fe(mesh, fe_parameters, material, loads, world);
      fe.run();
      out << "FE: " << fe.statistics().n_dofs << " DoFs, " << fe.statistics().cg_iterations << " CG iterations\n";

      // 5. FE -> PD: the FE displacement at the barycentres, with the PD
      //    solution's gauge (no rigid motion).
      std::vector<double> fe_u =
        coupling::fe_to_particles(fe.mapping(), fe.dof_handler(), fe.solution(), model.particles);
      pd::remove_rigid_motion(model.particles, fe_u);

      // 6. The error of PD against FE.
      const double error = coupling::relative_l2_difference(model.particles, u, fe_u);
      out << "PD against FE: relative L2 difference of u " << error << "\n";
      // B1's target for m = 3 with the correction: 2 %
      return relaxed.converged && error <= 0.02 ? 0 : 1;
    }
  catch (const std::exception &e)
    {
      std::cerr << "step-1: " << e.what() << std::endl;
      return 2;
    }
}
