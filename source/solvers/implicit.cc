// The implicit quasi-static PD solver (doc/theory.md §6): the small-displacement
// stiffness assembled row by row, solved by CG + AMG or a sparse Cholesky.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/parallel.h>
#include <pdfe/base/rigid_mode_amg.h>
#include <pdfe/base/rigid_pins.h>
#include <pdfe/base/stop_signal.h>
#include <pdfe/base/timing.h>
#include <pdfe/pd/distributed.h>
#include <pdfe/pd/fracture.h>
#include <pdfe/pd/pieces.h>
#include <pdfe/solvers/implicit.h>

#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/lac/trilinos_vector.h>

#include <Epetra_CrsMatrix.h>
#include <Epetra_IntSerialDenseVector.h>
#include <Epetra_Map.h>
#include <Epetra_MpiComm.h>
#include <cholmod.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <ostream>
#include <sstream>

namespace pdfe::solvers
{
  using namespace dealii;

  namespace
  {
    /// CG is preconditioned by AMG, so this many iterations means it failed.
    constexpr unsigned int max_cg_iterations = 2000;

    /// A direct solve with a larger relative residual is singular or ill-conditioned.
    constexpr double max_direct_residual = 1e-8;

    /// What a failed solve says about the system.
    const char *const singular_hint = "the stiffness is singular or ill-conditioned (a mechanism, or particles held by "
                                      "too few bonds or supports)";

    std::string
    particle_text(const pd::Particles &particles, const unsigned int i)
    {
      std::ostringstream s;
      s << "particle " << i << " at (" << particles.position[2 * i] << ", " << particles.position[2 * i + 1] << ")";
      return s.str();
    }

    /// The unit bond vector e of family entry @p b of particle @p i.
    std::array<double, 2>
    direction(const pd::Particles &particles, const pd::Family &family, const std::size_t i, const std::size_t b)
    {
      const auto        &x = particles.position;
      const unsigned int j = family.neighbours[b];
      const double       l = pd::reference_length(x, static_cast<unsigned int>(i), j);
      return {(x[2 * j] - x[2 * i]) / l, (x[2 * j + 1] - x[2 * i + 1]) / l};
    }

    /// One linear solve: the correction du and its cost.
    struct LinearSolve
    {
      std::vector<double> du;
      unsigned int        iterations    = 0;
      double              setup_seconds = 0;
      double              solve_seconds = 0;
    };

    /// This rank's even share [first, last) of @p n particles.
    std::pair<std::size_t, std::size_t>
    particle_share(const std::size_t n, const MPI_Comm communicator)
    {
      const std::size_t ranks = Utilities::MPI::n_mpi_processes(communicator);
      const std::size_t rank  = Utilities::MPI::this_mpi_process(communicator);
      return {n * rank / ranks, n * (rank + 1) / ranks};
    }

    /// CG over the ranks of @p communicator, each on the rows of its
    /// particles @p share (particle_share; the other rows of @p rows may be empty).
    LinearSolve
    solve_cg_amg(const StiffnessRows &rows, const pd::Particles &particles,
                 const std::pair<std::size_t, std::size_t> &share, const double tolerance,
                 ImplicitSolver::Preconditioner &cache, const std::vector<double> &start_value,
                 const MPI_Comm communicator)
    {
      LinearSolve       result;
      auto              start = Clock::now();
      const std::size_t first = 2 * share.first, last = 2 * share.second;
      auto              matrix = ImplicitSolver::to_epetra(rows, first, last, communicator);

      // Smoothed aggregation of the 2 x 2 blocks of each particle, with the
      // exact null space of the PD stiffness: the three rigid-body modes (the
      // rotation as well: e e^T (u_j - u_i) vanishes for u = w e_z x x).
      // Kept for the stage's next solves (doc/theory.md §6): their matrices
      // differ by broken bonds and holds only, and it is rebuilt once CG needs
      // twice the iterations it took when it was new.
      const bool rebuild =
        !cache.amg || cache.n_rows != rows.n_rows() || cache.last_iterations > 2 * cache.first_iterations + 10;
      if (rebuild)
        {
          TrilinosWrappers::PreconditionAMG::AdditionalData data;
          data.elliptic              = true;
          data.smoother_sweeps       = 2;
          data.aggregation_threshold = 1e-4;
          cache.amg.reset();
          cache.matrix = std::move(matrix);
          cache.amg    = std::make_unique<TrilinosWrappers::PreconditionAMG>();
          initialize_rigid_mode_amg(*cache.amg, *cache.matrix, data,
                                    std::vector<double>(particles.position.begin() + first,
                                                        particles.position.begin() + last));
          cache.n_rows = rows.n_rows();
        }
      result.setup_seconds = seconds_since(start);

      start = Clock::now();
      IndexSet owned(rows.n_rows());
      owned.add_range(first, last);
      TrilinosWrappers::MPI::Vector rhs(owned, communicator), du(owned, communicator);
      for (std::size_t d = first; d < last; ++d)
        {
          rhs[d] = rows.rhs[d];
          // the previous solution as the start
          if (start_value.size() == rows.n_rows())
            du[d] = start_value[d];
        }
      const double               rhs_norm = rhs.l2_norm();
      SolverControl              control(max_cg_iterations, tolerance * rhs_norm);
      TrilinosWrappers::SolverCG cg(control);
      try
        {
          cg.solve(matrix ? *matrix : *cache.matrix, du, rhs, *cache.amg);
        }
      catch (const SolverControl::NoConvergence &failure)
        {
          cache.amg.reset();
          std::ostringstream message;
          message << "implicit: CG did not converge in " << failure.last_step << " iterations (relative residual "
                  << failure.last_residual / rhs_norm << ", tolerance " << tolerance << "): " << singular_hint;
          throw NumericalFailure(message.str());
        }
      catch (const dealii::ExceptionBase &)
        {
          // AztecOO's numerical breakdown (an indefinite or singular system)
          cache.amg.reset();
          throw NumericalFailure(std::string("implicit: CG broke down (AztecOO numerical breakdown): ") +
                                 singular_hint);
        }
      cache.last_iterations = control.last_step();
      if (rebuild)
        cache.first_iterations = control.last_step();
      result.iterations    = control.last_step();
      result.du            = pd::gather_in_rank_order(std::vector<double>(du.begin(), du.end()), communicator);
      result.solve_seconds = seconds_since(start);
      return result;
    }

  } // namespace

  /// CHOLMOD's factor of the last direct solve, and what it factorised (doc/theory.md §6).
  struct ImplicitSolver::DirectFactor
  {
    cholmod_common            common;
    cholmod_factor           *L = nullptr;
    std::vector<double>       w;    ///< the pair weights it holds
    std::vector<std::uint8_t> held; ///< the held degrees of freedom (rows of the diagonal only)

    DirectFactor()
    {
      cholmod_start(&common);
      common.print = 0;
    }
    ~DirectFactor()
    {
      if (L)
        cholmod_free_factor(&L, &common);
      cholmod_finish(&common);
    }
    DirectFactor(const DirectFactor &) = delete;
    DirectFactor &
    operator=(const DirectFactor &) = delete;
  };

  namespace
  {
    /**
     * The factor of the last solve made that of the new weights @p w by a
     * rank-k downdate (doc/theory.md §6): each pair whose weight fell by
     * dw (a broken bond) takes dw g g^T off, g = e at particle i and -e at j
     * over the free degrees of freedom. False (nothing changed) when the
     * holds differ, a weight grew, too many pairs changed, or a pivot of the
     * downdated factor is not clearly positive (the factor is then freed):
     * the matrix is factorised anew. The caller records w and the holds.
     */
    bool
    downdate(ImplicitSolver::DirectFactor &f, const std::vector<double> &w, const std::vector<std::uint8_t> &held,
             const pd::Particles &particles, const pd::Family &family)
    {
      if (!f.L || f.w.size() != w.size() || f.held != held)
        return false;
      std::vector<std::pair<std::size_t, double>> fallen; // entry (i < j), dw
      for (std::size_t i = 0; i < family.n_particles(); ++i)
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          if (family.neighbours[b] > i && w[b] != f.w[b])
            {
              if (w[b] > f.w[b])
                return false;
              fallen.emplace_back(b, f.w[b] - w[b]);
            }
      if (fallen.empty())
        return true;
      const std::size_t n = held.size();
      if (fallen.size() > n / 50)
        return false;
      const int       *perm = static_cast<const int *>(f.L->Perm);
      std::vector<int> inverse(n);
      for (std::size_t k = 0; k < n; ++k)
        inverse[perm[k]] = static_cast<int>(k);
      cholmod_sparse *C =
        cholmod_allocate_sparse(n, fallen.size(), 4 * fallen.size(), 1, 1, 0, CHOLMOD_REAL, &f.common);
      if (!C)
        return false;
      auto *p  = static_cast<int *>(C->p);
      auto *r  = static_cast<int *>(C->i);
      auto *x  = static_cast<double *>(C->x);
      int   nz = 0;
      for (std::size_t k = 0; k < fallen.size(); ++k)
        {
          const auto [b, dw]                       = fallen[k];
          const std::size_t                   i    = family.owner(b);
          const unsigned int                  j    = family.neighbours[b];
          const auto                          e    = direction(particles, family, i, b);
          const double                        root = std::sqrt(dw);
          std::vector<std::pair<int, double>> column;
          for (unsigned int c = 0; c < 2; ++c)
            {
              if (!held[2 * i + c])
                column.emplace_back(inverse[2 * i + c], root * e[c]);
              if (!held[2 * j + c])
                column.emplace_back(inverse[2 * j + c], -root * e[c]);
            }
          std::sort(column.begin(), column.end());
          p[k] = nz;
          for (const auto &[row, value] : column)
            r[nz] = row, x[nz++] = value;
        }
      p[fallen.size()] = nz;
      const int ok     = cholmod_updown(0, C, f.L, &f.common);
      cholmod_free_sparse(&C, &f.common);
      // LDL': the pivot D_k is the first entry of column k
      bool positive = ok && f.common.status == CHOLMOD_OK;
      if (positive)
        {
          const auto *lp      = static_cast<const int *>(f.L->p);
          const auto *lx      = static_cast<const double *>(f.L->x);
          double      largest = 0, smallest = std::numeric_limits<double>::infinity();
          for (std::size_t k = 0; k < n; ++k)
            {
              largest  = std::max(largest, lx[lp[k]]);
              smallest = std::min(smallest, lx[lp[k]]);
            }
          positive = std::isfinite(largest) && smallest > 1e-12 * largest;
        }
      if (!positive)
        cholmod_free_factor(&f.L, &f.common);
      return positive;
    }

    /**
     * CHOLMOD: the factor @p f holds unless @p factorise (then K is
     * analysed and factorised anew into f), then the triangular solves.
     */
    LinearSolve
    solve_direct(const StiffnessRows &rows, ImplicitSolver::DirectFactor &f, const bool factorise)
    {
      LinearSolve result;
      auto        start = Clock::now();
      if (factorise)
        {
          // CHOLMOD reads the rows of the symmetric matrix as its columns
          std::vector<int> offsets(rows.offsets.begin(), rows.offsets.end());
          std::vector<int> columns(rows.columns.begin(), rows.columns.end());
          if (f.L)
            cholmod_free_factor(&f.L, &f.common);
          f.common.supernodal = CHOLMOD_SUPERNODAL;
          cholmod_sparse K{};
          K.nrow = K.ncol = rows.n_rows();
          K.nzmax         = rows.values.size();
          K.p             = offsets.data();
          K.i             = columns.data();
          K.x             = const_cast<double *>(rows.values.data());
          K.stype         = 1;
          K.itype         = CHOLMOD_INT;
          K.xtype         = CHOLMOD_REAL;
          K.dtype         = CHOLMOD_DOUBLE;
          K.sorted        = 1;
          K.packed        = 1;
          f.L             = cholmod_analyze(&K, &f.common);
          if (f.L)
            cholmod_factorize(&K, f.L, &f.common);
          if (!f.L || f.common.status != CHOLMOD_OK)
            {
              const bool         not_positive = f.L && f.common.status == CHOLMOD_NOT_POSDEF;
              std::ostringstream message;
              message << "implicit: the Cholesky factorisation failed ("
                      << (not_positive ? "not positive definite at column " + std::to_string(f.L->minor) :
                                         "CHOLMOD status " + std::to_string(f.common.status))
                      << "): " << singular_hint;
              const unsigned int column =
                not_positive ? static_cast<const int *>(f.L->Perm)[f.L->minor] : 0; // the original row
              if (f.L)
                cholmod_free_factor(&f.L, &f.common);
              if (not_positive)
                throw MechanismFailure(message.str(), column / 2);
              throw NumericalFailure(message.str());
            }
        }
      result.setup_seconds = seconds_since(start);

      start = Clock::now();
      cholmod_dense b{};
      b.nrow = b.d = b.nzmax = rows.n_rows();
      b.ncol                 = 1;
      b.x                    = const_cast<double *>(rows.rhs.data());
      b.xtype                = CHOLMOD_REAL;
      b.dtype                = CHOLMOD_DOUBLE;
      cholmod_dense *x       = cholmod_solve(CHOLMOD_A, f.L, &b, &f.common);
      const auto    *values  = static_cast<const double *>(x->x);
      result.du.assign(values, values + rows.n_rows());
      cholmod_free_dense(&x, &f.common);
      result.iterations    = 1;
      result.solve_seconds = seconds_since(start);
      return result;
    }
  } // namespace

  ImplicitSolver::ImplicitSolver(const pd::Particles &particles_, const pd::Family &family_, const pd::Bonds &bonds_,
                                 const Parameters &parameters_, const std::vector<unsigned int> &model_reverse)
    : particles(particles_)
    , family(family_)
    , bonds(bonds_)
    , parameters(parameters_)
    , own_reverse(model_reverse.empty() ? pd::reverse_entries(family_) : std::vector<unsigned int>())
    , reverse(model_reverse.empty() ? own_reverse : model_reverse)
  {}

  ImplicitSolver::ImplicitSolver(const pd::Particles &particles_, const pd::Family &family_, const pd::Bonds &bonds_,
                                 const Parameters &parameters_)
    : ImplicitSolver(particles_, family_, bonds_, parameters_, {})
  {}

  ImplicitSolver::ImplicitSolver(const pd::Model &model, const Parameters &parameters_, const Loading &loading_,
                                 const MPI_Comm communicator_)
    : ImplicitSolver(model.particles, model.family, model.bonds, parameters_, model.reverse)
  {
    loading      = loading_;
    communicator = communicator_;
  }

  std::vector<double>
  ImplicitSolver::pair_stiffness() const
  {
    std::vector<double> w(family.n_entries());
    const auto         &v = particles.volume;
    parallel::for_each_range(family.n_particles(), [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
          {
            // the same operations in both directions, lower particle first,
            // so that w_ij == w_ji bitwise (also where the compiler fuses a
            // multiply and an add)
            const unsigned int j     = family.neighbours[b];
            const bool         lower = i < j;
            const std::size_t  first = lower ? b : reverse[b], second = lower ? reverse[b] : b;
            const double       v_first = v[lower ? i : j], v_second = v[lower ? j : i];
            w[b] = (v_first * static_cast<double>(bonds.stiffness[first]) +
                    v_second * static_cast<double>(bonds.stiffness[second])) /
                   2;
          }
    });
    return w;
  }

  StiffnessRows
  ImplicitSolver::assemble(const std::vector<std::uint8_t> &held, const std::vector<double> &values,
                           const std::vector<double> &force, const std::size_t first, const std::size_t last) const
  {
    return assemble(pair_stiffness(), held, values, force, first, std::min<std::size_t>(last, particles.size()));
  }

  StiffnessRows
  ImplicitSolver::assemble(const std::vector<double> &w, const std::vector<std::uint8_t> &held,
                           const std::vector<double> &values, const std::vector<double> &force, const std::size_t first,
                           const std::size_t last) const
  {
    const std::size_t n  = particles.size();
    const auto       &nb = family.neighbours;
    StiffnessRows     rows;
    rows.offsets.assign(2 * n + 1, 0);
    rows.rhs.resize(2 * n);

    // row lengths: the diagonal for a held row, else the free columns (the
    // rows of particles outside [first, last) stay empty)
    parallel::for_each_range(last - first, [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = first + begin; i < first + end; ++i)
        {
          std::size_t free_columns = !held[2 * i] + !held[2 * i + 1];
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            if (w[b] > 0)
              free_columns += !held[2 * nb[b]] + !held[2 * nb[b] + 1];
          for (unsigned int c = 0; c < 2; ++c)
            rows.offsets[2 * i + c + 1] = held[2 * i + c] ? 1 : free_columns;
        }
    });
    std::partial_sum(rows.offsets.begin(), rows.offsets.end(), rows.offsets.begin());
    rows.columns.resize(rows.offsets.back());
    rows.values.resize(rows.offsets.back());

    parallel::for_each_range(last - first, [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = first + begin; i < first + end; ++i)
        {
          // The products e_c e_d before the weight, so that the entries of
          // (i, j) and (j, i) are bitwise the same: e_ji = -e_ij.
          double diagonal[2][2] = {{0, 0}, {0, 0}};
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            if (w[b] > 0)
              {
                const auto e = direction(particles, family, i, b);
                diagonal[0][0] += w[b] * (e[0] * e[0]);
                diagonal[0][1] += w[b] * (e[0] * e[1]);
                diagonal[1][1] += w[b] * (e[1] * e[1]);
              }
          diagonal[1][0] = diagonal[0][1];
          for (unsigned int c = 0; c < 2; ++c)
            {
              const std::size_t row = 2 * i + c;
              std::size_t       pos = rows.offsets[row];
              if (held[row])
                {
                  // keeps K's scale, so that AMG and Cholesky see a uniform diagonal
                  rows.columns[pos] = row;
                  rows.values[pos]  = diagonal[c][c] > 0 ? diagonal[c][c] : 1.;
                  rows.rhs[row]     = 0;
                  continue;
                }
              double     rhs  = force[row];
              const auto emit = [&](const unsigned int column, const double value) {
                if (held[column])
                  rhs -= value * values[column];
                else
                  {
                    rows.columns[pos] = column;
                    rows.values[pos]  = value;
                    ++pos;
                  }
              };
              bool own_done = false; // columns in increasing order: i among its neighbours
              for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
                if (w[b] > 0)
                  {
                    const unsigned int j = nb[b];
                    if (!own_done && j > i)
                      {
                        emit(2 * i, diagonal[c][0]);
                        emit(2 * i + 1, diagonal[c][1]);
                        own_done = true;
                      }
                    const auto e = direction(particles, family, i, b);
                    emit(2 * j, -w[b] * (e[c] * e[0]));
                    emit(2 * j + 1, -w[b] * (e[c] * e[1]));
                  }
              if (!own_done)
                {
                  emit(2 * i, diagonal[c][0]);
                  emit(2 * i + 1, diagonal[c][1]);
                }
              Assert(pos == rows.offsets[row + 1], ExcInternalError());
              rows.rhs[row] = rhs;
            }
        }
    });
    return rows;
  }

  std::unique_ptr<Epetra_CrsMatrix>
  ImplicitSolver::to_epetra(const StiffnessRows &rows, const std::size_t first, std::size_t last,
                            const MPI_Comm communicator)
  {
    // The compressed rows copied into Epetra's own arrays (the EpetraExt
    // way; the row-by-row insertion searches each row for duplicates), with
    // columns as local indices: the owned rows first, in order, then the
    // other ranks' columns by increasing global index (one rank: the column
    // map is the row map).
    last = std::min(last, rows.n_rows());
    const Epetra_MpiComm comm(communicator);
    const std::size_t    n_owned = last - first;
    const std::size_t    nnz     = rows.offsets[last] - rows.offsets[first];
    AssertThrow(rows.values.size() < static_cast<std::size_t>(std::numeric_limits<int>::max()),
                ExcMessage("implicit: more matrix entries than Epetra's int indices hold"));
    std::vector<int> local(rows.n_rows(), -1), column_gids(n_owned);
    std::iota(column_gids.begin(), column_gids.end(), static_cast<int>(first));
    for (std::size_t d = first; d < last; ++d)
      local[d] = static_cast<int>(d - first);
    std::vector<int> others;
    for (std::size_t k = rows.offsets[first]; k < rows.offsets[last]; ++k)
      if (local[rows.columns[k]] == -1)
        {
          local[rows.columns[k]] = -2; // seen; numbered below
          others.push_back(static_cast<int>(rows.columns[k]));
        }
    std::sort(others.begin(), others.end());
    for (const int g : others)
      {
        local[g] = static_cast<int>(column_gids.size());
        column_gids.push_back(g);
      }
    // contiguous, in rank order: rank r's rows start at the sum of the earlier ranks', first
    const Epetra_Map row_map(static_cast<int>(rows.n_rows()), static_cast<int>(n_owned), 0, comm);
    AssertThrow(row_map.MinMyGID() == static_cast<int>(first) || n_owned == 0,
                ExcMessage("implicit: the ranks' rows are not contiguous in rank order"));
    const Epetra_Map column_map(-1, static_cast<int>(column_gids.size()), column_gids.data(), 0, comm);
    auto             matrix = std::make_unique<Epetra_CrsMatrix>(Copy, row_map, column_map, 0);
    matrix->ExpertMakeUniqueCrsGraphData();
    Epetra_IntSerialDenseVector &offsets = matrix->ExpertExtractIndexOffset();
    Epetra_IntSerialDenseVector &columns = matrix->ExpertExtractIndices();
    double                     *&values  = matrix->ExpertExtractValues();
    offsets.Resize(static_cast<int>(n_owned) + 1);
    columns.Resize(static_cast<int>(nnz));
    delete[] values;
    values = new double[nnz];
    std::vector<std::pair<int, double>> row; // an owned row, by local column index
    for (std::size_t d = first; d < last; ++d)
      {
        const std::size_t begin              = rows.offsets[d] - rows.offsets[first];
        offsets[static_cast<int>(d - first)] = static_cast<int>(begin);
        row.clear();
        for (std::size_t k = rows.offsets[d]; k < rows.offsets[d + 1]; ++k)
          row.emplace_back(local[rows.columns[k]], rows.values[k]);
        std::sort(row.begin(), row.end());
        for (std::size_t k = 0; k < row.size(); ++k)
          {
            columns[static_cast<int>(begin + k)] = row[k].first;
            values[begin + k]                    = row[k].second;
          }
      }
    offsets[static_cast<int>(n_owned)] = static_cast<int>(nnz);
    AssertThrow(matrix->ExpertStaticFillComplete(row_map, row_map) == 0,
                ExcMessage("Epetra_CrsMatrix::ExpertStaticFillComplete failed"));
    return matrix;
  }

  std::vector<double>
  ImplicitSolver::internal_force(const std::vector<double> &u) const
  {
    return internal_force(pair_stiffness(), u);
  }

  std::vector<double>
  ImplicitSolver::internal_force(const std::vector<double> &w, const std::vector<double> &u) const
  {
    std::vector<double> f(u.size());
    parallel::for_each_range(particles.size(), [&](const std::size_t begin, const std::size_t end) {
      for (std::size_t i = begin; i < end; ++i)
        {
          double sum[2] = {0, 0};
          for (std::size_t b = family.offsets[i]; b < family.offsets[i + 1]; ++b)
            if (w[b] > 0)
              {
                const unsigned int j  = family.neighbours[b];
                const auto         e  = direction(particles, family, i, b);
                const double       de = e[0] * (u[2 * j] - u[2 * i]) + e[1] * (u[2 * j + 1] - u[2 * i + 1]);
                sum[0] += w[b] * de * e[0];
                sum[1] += w[b] * de * e[1];
              }
          f[2 * i]     = sum[0];
          f[2 * i + 1] = sum[1];
        }
    });
    return f;
  }

  ImplicitSolver::Holds
  ImplicitSolver::hold_pieces(const std::vector<double> &w, const std::vector<std::uint8_t> &prescribed,
                              const std::vector<double> &body_force, const bool free_body) const
  {
    // Pieces joined by intact bonds (doc/theory.md §13). A piece that its
    // supports hold needs nothing; the largest piece of a free body gets
    // three pins (the gauge); a piece the supports hold only partly gets pins
    // against the rigid motions they leave free (held where it is); an
    // unsupported piece is frozen where it is. A piece driven along a free
    // rigid motion by its load has no equilibrium.
    const unsigned int  n = particles.size();
    std::vector<double> force(2 * n);
    for (std::size_t d = 0; d < force.size(); ++d)
      force[d] = body_force[d] * particles.volume[d / 2];
    double total = 0;
    for (const double f : force)
      total += std::abs(f);
    unsigned int n_pieces = 0;
    auto         of       = pd::connected_pieces(family, w, n_pieces);
    const auto   pieces   = pd::describe_pieces(particles, std::move(of), n_pieces, prescribed, force);

    Holds holds;
    holds.frozen.assign(n, 0);
    std::vector<std::vector<unsigned int>> members(pieces.size());
    for (unsigned int i = 0; i < n; ++i)
      members[pieces.of[i]].push_back(i);
    for (unsigned int k = 0; k < pieces.size(); ++k)
      {
        const pd::Piece &p     = pieces.list[k];
        const bool       gauge = free_body && k == pieces.largest;
        if (p.held)
          continue;
        if (!gauge && p.driving_force > 1e-6 * total)
          {
            std::ostringstream message;
            message << "implicit: " << p.size << " particle" << (p.size > 1 ? "s" : "")
                    << " (the first: " << particle_text(particles, p.first) << ") " << (p.size > 1 ? "are" : "is")
                    << (p.supported ? " held only partly" :
                        free_body   ? " detached from the body" :
                                      " detached from the supports")
                    << " and loaded along a free rigid motion, so no equilibrium exists";
            throw NumericalFailure(message.str());
          }
        if (!gauge && !p.supported)
          {
            for (const unsigned int i : members[k])
              holds.frozen[i] = 1;
            continue;
          }
        // pins against the rigid motions left free
        std::vector<Point<2>>                          points;
        std::vector<std::uint8_t>                      can_pin;
        std::vector<std::pair<Point<2>, unsigned int>> held_points;
        for (const unsigned int i : members[k])
          {
            points.emplace_back(particles.position[2 * i], particles.position[2 * i + 1]);
            for (unsigned int c = 0; c < 2; ++c)
              {
                can_pin.push_back(!prescribed[2 * i + c]);
                if (prescribed[2 * i + c])
                  held_points.emplace_back(points.back(), c);
              }
          }
        const RigidPins pins = rigid_motion_pins(points, can_pin, held_points);
        if (!pins.complete)
          throw NumericalFailure("implicit: no degrees of freedom are left to pin the free rigid motions of " +
                                 particle_text(particles, p.first) + " and its piece");
        for (const auto &pin : pins.pins)
          holds.pins.push_back(2 * members[k][pin.point] + pin.component);
      }

    // A particle whose intact bonds lie along one line (hanging by one bond,
    // after fracture) is a mechanism across it: marked 2, for a spring to
    // ground of 1e-6 of its stiffness (holding it would support the body)
    for (unsigned int i = 0; i < n; ++i)
      {
        if (holds.frozen[i] || prescribed[2 * i] || prescribed[2 * i + 1])
          continue;
        if (pd::bonds_along_one_line(particles, family, w, i))
          holds.frozen[i] = 2;
      }
    return holds;
  }

  double
  ImplicitSolver::residual_norm(const std::vector<double> &force, const std::vector<std::uint8_t> &prescribed,
                                const std::vector<double> &u) const
  {
    const std::vector<double> f_int = internal_force(u);
    double                    sum   = 0;
    for (std::size_t d = 0; d < u.size(); ++d)
      if (!prescribed[d])
        sum += std::pow(force[d] + f_int[d], 2);
    return std::sqrt(sum);
  }

  namespace
  {
    /**
     * The nodal force f_i = V_i b_i; without supports less the volume-weighted
     * rigid part of b over the particles not frozen (@p frozen != 1), the reaction
     * of the gauge (as in ADR), so that f is self-equilibrated on the body.
     */
    std::vector<double>
    load(const pd::Particles &particles, const std::vector<double> &body_force, const bool remove_rigid_modes,
         const std::vector<std::uint8_t> &frozen)
    {
      const std::size_t   n = particles.size();
      const auto         &x = particles.position;
      std::vector<double> f(2 * n);
      for (std::size_t d = 0; d < f.size(); ++d)
        f[d] = body_force[d] * particles.volume[d / 2];
      if (!remove_rigid_modes)
        return f;
      // b - (a + w e_z x (x - c)) with the volume-weighted fit (a, w)
      double volume = 0, c[2] = {0, 0};
      for (std::size_t i = 0; i < n; ++i)
        if (frozen[i] != 1)
          {
            volume += particles.volume[i];
            c[0] += particles.volume[i] * x[2 * i];
            c[1] += particles.volume[i] * x[2 * i + 1];
          }
      c[0] /= volume;
      c[1] /= volume;
      double force[2] = {0, 0}, moment = 0, polar = 0;
      for (std::size_t i = 0; i < n; ++i)
        if (frozen[i] != 1)
          {
            const double rx = x[2 * i] - c[0], ry = x[2 * i + 1] - c[1];
            force[0] += f[2 * i];
            force[1] += f[2 * i + 1];
            moment += rx * f[2 * i + 1] - ry * f[2 * i];
            polar += particles.volume[i] * (rx * rx + ry * ry);
          }
      for (std::size_t i = 0; i < n; ++i)
        if (frozen[i] != 1)
          {
            const double rx = x[2 * i] - c[0], ry = x[2 * i + 1] - c[1], v = particles.volume[i];
            f[2 * i] -= v * (force[0] / volume - moment / polar * ry);
            f[2 * i + 1] -= v * (force[1] / volume + moment / polar * rx);
          }
      return f;
    }
  } // namespace

  Result
  ImplicitSolver::solve(const std::vector<double> &body_force, const FixedDofs &fixed, const bool remove_rigid_modes,
                        std::vector<double> &u, std::ostream *log)
  {
    const auto                start  = Clock::now();
    const std::size_t         n_dofs = 2 * particles.size();
    std::vector<std::uint8_t> prescribed(n_dofs, 0);
    std::vector<double>       values(n_dofs, 0.);
    for (std::size_t k = 0; k < fixed.dofs.size(); ++k)
      {
        prescribed[fixed.dofs[k]] = 1;
        values[fixed.dofs[k]]     = fixed.values[k];
      }
    const std::vector<double> w        = pair_stiffness();
    const Holds               holds    = hold_pieces(w, prescribed, body_force, remove_rigid_modes);
    const auto               &frozen   = holds.frozen;
    std::vector<std::uint8_t> held     = prescribed;
    const unsigned int        n_pinned = holds.pins.size();
    // pins of a partly held piece keep it where it is; the gauge's are at 0
    for (const unsigned int d : holds.pins)
      {
        held[d]   = 1;
        values[d] = remove_rigid_modes || u.size() != n_dofs ? 0. : u[d];
      }
    // frozen pieces stay where they are (the start value of u, else 0)
    for (std::size_t i = 0; i < particles.size(); ++i)
      if (frozen[i] == 1)
        for (unsigned int c = 0; c < 2; ++c)
          {
            held[2 * i + c]   = 1;
            values[2 * i + c] = u.size() == n_dofs ? u[2 * i + c] : 0.;
          }
    const std::vector<double> force = load(particles, body_force, remove_rigid_modes, frozen);
    for (std::size_t d = 0; d < n_dofs; ++d)
      if (!std::isfinite(force[d]) || !std::isfinite(values[d]))
        throw NumericalFailure("implicit: the load is not finite at " + particle_text(particles, d / 2));
    // The rows of K of the particles [first, last): with CG over more than
    // one rank, this rank's share (doc/theory.md §18.7); else all of them.
    // The right-hand side is gathered whole.
    const bool shared =
      Utilities::MPI::n_mpi_processes(communicator) > 1 && parameters.linear_solver == LinearSolver::cg_amg;
    const auto assemble_rows = [&](const std::pair<std::size_t, std::size_t> range, const bool gather) {
      StiffnessRows rows = assemble(w, held, values, force, range.first, range.second);
      if (gather)
        rows.rhs = pd::gather_in_rank_order(std::vector<double>(rows.rhs.begin() + 2 * range.first,
                                                                rows.rhs.begin() + 2 * range.second),
                                            communicator);
      // the spring to ground of a particle with collinear bonds: 1e-6 of the
      // trace of its own 2 x 2 block, on both components
      const auto diagonal = [&](const std::size_t d) -> double & {
        const auto begin = rows.columns.begin() + rows.offsets[d], end = rows.columns.begin() + rows.offsets[d + 1];
        return rows.values[std::lower_bound(begin, end, static_cast<unsigned int>(d)) - rows.columns.begin()];
      };
      for (std::size_t i = range.first; i < range.second; ++i)
        if (frozen[i] == 2 && !held[2 * i] && !held[2 * i + 1])
          {
            const double spring = 1e-6 * (diagonal(2 * i) + diagonal(2 * i + 1));
            diagonal(2 * i) += spring;
            diagonal(2 * i + 1) += spring;
          }
      return rows;
    };
    const std::pair<std::size_t, std::size_t> all_particles(0, particles.size());
    const auto        share   = particle_share(particles.size(), communicator); // all_particles on one rank
    StiffnessRows     rows    = shared ? assemble_rows(share, true) : assemble_rows(all_particles, false);
    const std::size_t entries = shared ? Utilities::MPI::sum(rows.columns.size(), communicator) : rows.columns.size();
    const double      assembly_seconds = seconds_since(start);
    if (log)
      *log << "  implicit: " << n_dofs << " unknowns, " << entries << " matrix entries, " << n_pinned
           << " pinned against rigid motion; assembled in " << assembly_seconds << " s" << std::endl;

    LinearSolve linear;
    bool        cg = parameters.linear_solver == LinearSolver::cg_amg;
    if (cg)
      try
        {
          std::vector<double> start_value;
          if (u.size() == n_dofs)
            {
              start_value = u;
              for (std::size_t d = 0; d < n_dofs; ++d)
                if (held[d])
                  start_value[d] = 0; // a held row solves K_dd x = 0
            }
          linear =
            solve_cg_amg(rows, particles, share, parameters.tolerance, preconditioner, start_value, communicator);
        }
      catch (const NumericalFailure &e)
        {
          // a damaged system can defeat CG + AMG: the direct solver decides
          if (log)
            *log << "  (" << e.what() << "; solved directly instead)" << std::endl;
          cg = false;
          if (shared)
            rows = assemble_rows(all_particles, false); // the direct solver is serial on every rank
        }
    bool downdated = false;
    if (!cg)
      {
        // after broken bonds only, the last factor downdated (doc/theory.md §6)
        if (!direct)
          direct = std::make_shared<DirectFactor>();
        const auto update_start     = Clock::now();
        const bool springs          = std::any_of(frozen.begin(), frozen.end(), [](const auto v) { return v == 2; });
        downdated                   = !springs && downdate(*direct, w, held, particles, family);
        const double update_seconds = seconds_since(update_start);
        n_factorisations += !downdated;
        linear = solve_direct(rows, *direct, !downdated);
        if (downdated)
          linear.setup_seconds += update_seconds;
        direct->w    = w;
        direct->held = held;
      }
    // the result goes to u only when it is accepted: a failed solve leaves u as it was
    const std::vector<double> start_value = u;
    const auto                reject      = [&](const auto &failure) {
      u = start_value;
      throw failure;
    };
    u.resize(n_dofs);
    for (std::size_t d = 0; d < n_dofs; ++d)
      u[d] = held[d] ? values[d] : linear.du[d];

    // a mechanism (a null-space component of the solution, after fracture):
    // no displacement may exceed the body's size
    const unsigned int worst = pd::farthest_moved(particles, u);
    const double       size  = particles.diameter();
    if (std::hypot(u[2 * worst], u[2 * worst + 1]) > size)
      {
        std::ostringstream message;
        message << "implicit: the displacement of " << particle_text(particles, worst) << " is "
                << std::hypot(u[2 * worst], u[2 * worst + 1]) << " m, more than the body's size " << size
                << " m: " << singular_hint;
        reject(MechanismFailure(message.str(), worst));
      }

    Result result;
    result.reference = std::sqrt(std::inner_product(rows.rhs.begin(), rows.rhs.end(), rows.rhs.begin(), 0.));
    std::vector<std::uint8_t> excluded = prescribed; // from the residual: held and frozen
    for (std::size_t d = 0; d < n_dofs; ++d)
      excluded[d] = excluded[d] || frozen[d / 2] != 0;
    const double residual = residual_norm(force, excluded, u);
    result.residual       = result.reference > 0 ? residual / result.reference : residual;
    const double bound    = cg ? 10 * parameters.tolerance : max_direct_residual;
    if (!(result.residual <= bound) && downdated)
      {
        direct.reset();
        u = start_value;
        return solve(body_force, fixed, remove_rigid_modes, u, log);
      }
    if (!(result.residual <= bound))
      {
        std::ostringstream message;
        message << "implicit: the solution leaves a relative residual " << result.residual << " (accepted: " << bound
                << "): "
                << (n_pinned > 0 && !remove_rigid_modes ?
                      "the load is not in equilibrium along the rigid motions the supports "
                      "leave free, or " :
                      "")
                << singular_hint;
        reject(NumericalFailure(message.str()));
      }
    if (remove_rigid_modes)
      pd::remove_rigid_motion(particles, u);
    last_holds = holds;

    result.converged         = true;
    result.iterations        = linear.iterations;
    result.linear_iterations = linear.iterations;
    result.setup_seconds     = assembly_seconds + linear.setup_seconds;
    result.solve_seconds     = linear.solve_seconds;
    result.seconds           = seconds_since(start);
    if (log)
      *log << "  implicit: " << (cg ? "cg-amg" : "direct") << " set-up " << linear.setup_seconds << " s, solve "
           << linear.solve_seconds << " s, " << linear.iterations << " linear iterations, relative residual "
           << result.residual << std::endl;
    return result;
  }

  Reaction
  ImplicitSolver::reaction(const pd::LoadedBody &body, const std::vector<double> &u, const double factor) const
  {
    const std::size_t         n = particles.size();
    const std::vector<double> w = pair_stiffness();
    // the holds of the last solve (none before one), and its load: for a free body less its rigid part
    const std::vector<std::uint8_t> frozen =
      last_holds.frozen.size() == n ? last_holds.frozen : std::vector<std::uint8_t>(n);
    std::vector<double> b(2 * n), applied(2 * n);
    for (std::size_t d = 0; d < 2 * n; ++d)
      {
        b[d]       = factor * body.load[d];
        applied[d] = b[d] * particles.volume[d / 2];
      }
    const std::vector<double> f = load(particles, b, body.free_body, frozen);
    std::vector<std::uint8_t> pinned(2 * n, 0);
    for (const unsigned int d : last_holds.pins)
      pinned[d] = 1;
    for (std::size_t i = 0; i < n; ++i)
      if (frozen[i] == 1)
        pinned[2 * i] = pinned[2 * i + 1] = 1;
    Reaction r = pd_reaction(body.model, internal_force(w, u), f, pinned);
    for (std::size_t i = 0; i < n; ++i)
      if (frozen[i] == 2 && !pinned[2 * i] && !pinned[2 * i + 1] && !body.held[2 * i] && !body.held[2 * i + 1])
        {
          // the spring to ground of a particle with collinear bonds (solve()), which holds it
          double trace = 0;
          for (std::size_t entry = family.offsets[i]; entry < family.offsets[i + 1]; ++entry)
            if (w[entry] > 0)
              {
                const auto e = direction(particles, family, i, entry);
                trace += w[entry] * (e[0] * e[0] + e[1] * e[1]);
              }
          for (unsigned int c = 0; c < 2; ++c)
            {
              r.pins[c] -= 1e-6 * trace * u[2 * i + c];
              r.residual[c] -= 1e-6 * trace * u[2 * i + c];
            }
        }
    if (body.free_body)
      {
        // the gauge takes the rigid part of the load out (doc/theory.md §4)
        r.load = r.load_magnitude = {{0, 0}};
        for (std::size_t d = 0; d < 2 * n; ++d)
          {
            r.add_load(d % 2, applied[d]);
            r.pins[d % 2] -= applied[d] - f[d];
          }
      }
    return r;
  }
} // namespace pdfe::solvers

namespace pdfe::solvers
{
  StageResult
  ImplicitSolver::run_stage(const LoadStage &stage, pd::LoadedBody &body, std::vector<double> &u,
                            StageObserver &observer)
  {
    StageResult r;
    const auto &m = body.model;
    // the AMG hierarchy and the CHOLMOD factor serve the re-solves of one
    // stage only: a run restarted at a stage (its checkpoint) then repeats
    // the uninterrupted one bit for bit
    preconditioner = Preconditioner();
    direct.reset();
    // the linear model's stretch decides (a rotation of a piece stretches no bond)
    body.kinematics          = pd::Kinematics::linearized;
    const double      factor = stage.factor;
    const std::size_t n_dofs = 2 * particles.size();
    const FixedDofs   fixed{m.constraints.dofs(), body.held_values(factor)};
    // under load control with nothing held away from 0, the solution is
    // linear in the load factor: a state at another load is a scaled one
    const bool scalable = std::any_of(body.load.begin(), body.load.end(), [](const double b) { return b != 0; }) &&
                          std::all_of(fixed.values.begin(), fixed.values.end(), [](const double v) { return v == 0; });
    std::size_t  batch = loading.bonds_per_solve, broken_in_stage = 0;
    double       start_capacity = -1; // the capacity at the stage's first solve
    unsigned int releases       = 0;
    r.factor                    = factor;
    for (unsigned int resolve = 0;; ++resolve)
      {
        std::vector<double> b(n_dofs);
        for (std::size_t d = 0; d < n_dofs; ++d)
          b[d] = factor * body.load[d];
        try
          {
            r.last = solve(b, fixed, body.free_body, u, nullptr);
          }
        catch (const MechanismFailure &mechanism)
          {
            // after fracture: a particle or a small group turning freely;
            // release the particle where it showed, re-solve
            const unsigned int i = mechanism.particle;
            if (body.breaking && body.broken_bonds > 0 && ++releases <= loading.max_resolves && !body.loaded_or_held(i))
              {
                body.release(i, u);
                continue;
              }
            if (body.breaking && body.broken_bonds > 0)
              {
                // a loaded or held particle moves freely: the cracked body is a
                // mechanism under the load, the linear analysis's structural failure
                std::ostringstream message;
                message << "the cracked body is a mechanism under the load at load factor " << factor << " ("
                        << particle_text(particles, i) << ", loaded or held, moves freely): the specimen has failed";
                body.specimen_failure = message.str();
                body.specimen_failed  = true;
              }
            else
              r.failure = mechanism.what();
            return r;
          }
        catch (const NumericalFailure &failure)
          {
            bool load_changed = false;
            if (body.check_pieces(factor, load_changed))
              r.failure = failure.what();
            return r;
          }
        ++r.iterations;
        r.setup_seconds += r.last.setup_seconds;
        r.solve_seconds += r.last.solve_seconds;
        r.linear_iterations += r.last.linear_iterations;
        if (stop_requested())
          {
            r.stopped = true;
            return r;
          }
        const std::size_t broken = body.break_bonds(u, batch);
        broken_in_stage += broken;
        observer.progress(r.iterations, broken_in_stage, factor, r.last.residual);
        if (body.last_broken.empty())
          {
            r.equilibrium = true;
            return r;
          }
        body.release_hanging(u);
        bool load_changed = false;
        if (!body.check_pieces(factor, load_changed))
          return r;
        if (scalable && batch > 0)
          {
            // the damaged body's capacity: s / s0 scales with the load
            const double ratio =
              pd::largest_stretch_ratio(particles, family, bonds, u, m.law, m.unbreakable, pd::Kinematics::linearized)
                .first;
            const double capacity = ratio > 0 ? factor / ratio : std::numeric_limits<double>::infinity();
            if (start_capacity < 0)
              start_capacity = capacity;
            // softening bonds: the saw-tooth's drops lower the capacity a
            // little on the way to an equilibrium, so it must fall clearly
            // (by 5 %, doc/theory.md §12)
            const double margin = m.law.kind == pd::BondLaw::Kind::bilinear ? 0.05 : 1e-9;
            if (capacity < std::min(start_capacity, factor) * (1 - margin) && resolve >= 10)
              {
                std::ostringstream message;
                message << "unstable crack growth under load control at load factor " << factor << ": after "
                        << resolve + 1 << " re-solves the damaged body can carry only load factor " << capacity
                        << " (its bonds' thresholds over their largest stretch), less than at the start of the step ("
                        << start_capacity << "): the specimen has failed";
                body.specimen_failure = message.str();
                body.specimen_failed  = true;
                return r;
              }
          }
        if (resolve + 1 >= loading.max_resolves)
          {
            r.failure = "Loading: bonds still break after " + std::to_string(loading.max_resolves) +
                        " re-solves at load factor " + std::to_string(factor) + " (Loading/Maximum re-solves)";
            return r;
          }
      }
  }
} // namespace pdfe::solvers

PDFE_REGISTER(pdfe::solvers::SolverRegistry, pdfe::solvers::ImplicitSolver, "implicit",
              "one linear solve K u = f of the small-displacement PD stiffness per state, with the symmetric "
              "pair weight (V_i k_ij + V_j k_ji)/2; fracture by sequentially linear analysis")
