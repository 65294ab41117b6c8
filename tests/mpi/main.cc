// GoogleTest main of the MPI unit tests (doc/theory.md §18), run whole under
// mpiexec at 1, 2 and 3 ranks: every rank runs every test (the tests are
// collective), only rank 0 prints, and a failure on any rank fails the run.
#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

int
main(int argc, char **argv)
{
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  ::testing::InitGoogleTest(&argc, argv);
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) != 0)
    delete ::testing::UnitTest::GetInstance()->listeners().Release(
      ::testing::UnitTest::GetInstance()->listeners().default_result_printer());
  const int failed = RUN_ALL_TESTS();
  // every rank's verdict: rank 0 reports the others' failures too
  return dealii::Utilities::MPI::max(failed, MPI_COMM_WORLD);
}
