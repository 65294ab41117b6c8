#pragma once

#include <pdfe/pd/family.h>
#include <pdfe/pd/particles.h>
#include <pdfe/scene/loads.h>

#include <deal.II/base/point.h>
#include <deal.II/base/symmetric_tensor.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/hp/fe_collection.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/grid/tria.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/sparse_matrix.h>
#include <deal.II/lac/sparsity_pattern.h>
#include <deal.II/lac/vector.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

namespace pdfe::coupling
{
  /// One unknown's dependence on others: (unknown index, weight) pairs.
  using Expansion = std::vector<std::pair<unsigned int, double>>;

  /**
   * The PD/FE hybrid on one triangulation (doc/theory.md §17): every active
   * cell is FE or PD. The unknowns are the FE degrees of freedom of the FE
   * cells and of the layer (PD cells sharing a vertex with an FE cell) that
   * touch no other PD cell (hanging ones eliminated), and the two
   * displacement components of every real particle (the particles of PD
   * cells). Each unknown gets the equation of its own model:
   *
   * - splice (the method): a real particle the PD equation over its whole
   *   family, where a family member in an FE cell (a ghost) takes the FE
   *   displacement at its barycentre, u_g = N U; an FE degree of freedom the
   *   FE equation over the FE cells and the layer, whose degrees of freedom
   *   on its inner edge are fitted to the nearby real particles by least
   *   squares, U_d = R u. The matrix is not symmetric.
   * - energy (a negative control only): the symmetric coupling of the energy
   *   FE over the FE cells + PD over every bond with a real end, the ghosts'
   *   forces returned to the FE rows by N^T. It has ghost forces: it fails
   *   the patch test, which shows that the test can fail.
   *
   * Linear (small-displacement) operators of the current bonds: the PD rows
   * are those of the implicit solver, sum_j w_ij e_ij e_ij^T (u_j - u_i).
   */
  class SpliceSystem
  {
  public:
    /**
     * Per active cell, what depends on its geometry only: the FE cell
     * matrix, and the strain of each shape function at the Gauss points of
     * degree p + 1 and the centre. Filled as cells are FE or layer cells;
     * shared by the systems an adaptive hybrid rebuilds on one mesh.
     */
    struct CellCache
    {
      std::vector<dealii::FullMatrix<double>>                 stiffness; ///< empty: not computed
      std::vector<std::vector<dealii::SymmetricTensor<2, 2>>> strain;    ///< [point * dofs per cell + dof]
    };

    /// The coupling of the PD and FE energies (doc/theory.md §17.2): the splice, or the energy-based one that fails the patch test.
    enum class Variant
    {
      splice,
      energy
    };

    /// Plane-stress linear elasticity of the FE cells.
    struct Elasticity
    {
      double youngs_modulus = 0;      ///< [Pa]
      double poissons_ratio = 1. / 3; ///< nu [-]
      double thickness      = 0;      ///< [m]
    };

    /**
     * @param pair_stiffness w_ij of each family entry (ImplicitSolver::pair_stiffness), 0 for a broken bond
     * @param is_pd per active cell index: 1 for a PD cell
     * @param fe_degree 1 or 2
     * @param cache the cell data of earlier systems on @p tria with the same degree and material (null: none)
     */
    SpliceSystem(const dealii::Triangulation<2> &tria, const pd::Particles &particles, const pd::Family &family,
                 const std::vector<double> &pair_stiffness, const std::vector<std::uint8_t> &is_pd,
                 unsigned int fe_degree, const Elasticity &elasticity, Variant variant = Variant::splice,
                 std::shared_ptr<CellCache> cache = {});

    /// All unknowns: the FE ones first, then 2 per real particle.
    unsigned int
    n_unknowns() const
    {
      return static_cast<unsigned int>(point.size());
    }
    /// The number of FE unknowns.
    unsigned int
    n_fe_unknowns() const
    {
      return n_fe;
    }
    /// Particles of FE cells in a real particle's family.
    unsigned int
    n_ghosts() const
    {
      return n_ghost;
    }
    /// PD cells that share a vertex with an FE cell.
    unsigned int
    n_layer_cells() const
    {
      return n_layer;
    }

    /// Per active cell: 0 FE, 1 ghost (an FE cell whose particle is a ghost), 2 layer, 3 PD (not layer).
    const std::vector<std::uint8_t> &
    cell_model() const
    {
      return kind_of_cell;
    }

    /// Where unknown r lives (the support point of an FE unknown, the particle of a PD one) [m].
    const dealii::Point<2> &
    unknown_point(const unsigned int r) const
    {
      return point[r];
    }
    /// The displacement component (0, 1) of unknown r.
    unsigned int
    unknown_component(const unsigned int r) const
    {
      return component[r];
    }
    /// Whether unknown r is an FE unknown whose support point lies on the boundary of the mesh.
    bool
    on_boundary(const unsigned int r) const
    {
      return at_boundary[r] != 0;
    }
    /// The unknown of component @p k of particle @p i, or n_unknowns() if i is not real.
    unsigned int
    particle_unknown(const unsigned int i, const unsigned int k) const
    {
      return real_position[i] == invalid ? n_unknowns() : n_fe + 2 * real_position[i] + k;
    }

    /// The stiffness K of the coupled equations (force [N] per displacement [m]), rows in unknown order.
    const dealii::SparseMatrix<double> &
    matrix() const
    {
      return stiffness;
    }

    /**
     * K q = f with the unknowns marked in @p held set to their values in
     * @p values: their rows replaced by q_r = values_r (scaled by the row's
     * diagonal, so that the pivots stay balanced), into @p k and @p rhs.
     */
    void
    held_system(const std::vector<double> &f, const std::vector<std::uint8_t> &held, const std::vector<double> &values,
                dealii::SparseMatrix<double> &k, dealii::Vector<double> &rhs) const;

    /// Solves held_system() by UMFPACK.
    std::vector<double>
    solve(const std::vector<double> &f, const std::vector<std::uint8_t> &held, const std::vector<double> &values) const;

    /**
     * The FE rows' load of @p tractions at load factor 1 [N]: the tractions
     * on faces of FE and layer cells (a PD cell's face, a layer cell's too,
     * loads its particle through the body force, doc/theory.md §4).
     */
    std::vector<double>
    traction_force(const std::vector<scene::TractionLoad> &tractions) const;

    /**
     * Marks in @p held, with their values at @p factor in @p values, the FE
     * unknowns that @p loads prescribe: those on the loaded faces of FE and
     * layer cells; for a point support the FE unknowns nearest the point, unless a
     * real particle is nearer (then the PD constraints hold it). A face
     * load leaves the rows marked already as they are. With @p load_of, the
     * index in @p loads of the load that marks each row is set in it too.
     */
    void
    hold_prescribed(const std::vector<scene::DisplacementLoad> &loads, double factor, std::vector<std::uint8_t> &held,
                    std::vector<double> &values, std::vector<unsigned int> *load_of = nullptr) const;

    /**
     * Removes the bond of family entry @p b (from real particle @p i to a
     * real particle), of pair stiffness @p w, from the PD rows of @p i: a
     * broken bond (doc/theory.md §17.7). Ghost bonds never break.
     */
    void
    remove_bond(const pd::Particles &particles, const pd::Family &family, unsigned int i, std::size_t b, double w);

    /// The strain of the FE field at the centre of every FE cell (per active cell; 0 for the PD cells).
    std::vector<dealii::SymmetricTensor<2, 2>>
    fe_strain(const std::vector<double> &q) const;

    /**
     * Per active cell, the largest principal strain max(ε₁, 0) of the FE
     * field of @p q over the Gauss points of degree p + 1 and the centre of
     * each FE cell (doc/theory.md §17.8): a bond in that cell, were it PD,
     * would stretch at most this much. 0 in PD cells.
     */
    std::vector<double>
    fe_principal_strain(const std::vector<double> &q) const;

    /// The displacement of every particle (2 per particle): q for a real one, N U for one in an FE cell.
    std::vector<double>
    particle_displacement(const std::vector<double> &q) const;

  private:
    /**
     * @p visit(cell, point, strain) for the FE field of @p q at the Gauss
     * points of degree p + 1 and (the last point) the centre of every FE cell.
     */
    void
    for_each_fe_strain(const std::vector<double>                                        &q,
                       const std::function<void(unsigned int cell, unsigned int point,
                                                const dealii::SymmetricTensor<2, 2> &)> &visit) const;

    static constexpr unsigned int invalid = static_cast<unsigned int>(-1);

    /**
     * Per DoF, 1 for one that touches a cell of FE_Nothing (a vertex of one,
     * or a face shared with one): a layer DoF there takes the fit to the
     * real particles (doc/theory.md §17.2).
     */
    std::vector<std::uint8_t>
    fitted_dofs() const;

    /// The FE rows a DoF of an FE or layer cell adds to: itself or its hanging-node masters, FE unknowns only.
    Expansion
    rows_of(dealii::types::global_dof_index d) const;

    std::shared_ptr<CellCache>        cache;
    std::vector<std::uint8_t>         is_pd;
    double                            thickness = 0;
    dealii::hp::FECollection<2>       fe_collection;
    dealii::DoFHandler<2>             dofs;
    dealii::AffineConstraints<double> hanging;
    std::vector<unsigned int>         fe_unknown; ///< per DoF: its unknown, or invalid
    std::vector<std::uint8_t>         kind_of_cell;

    unsigned int                  n_fe    = 0;
    unsigned int                  n_ghost = 0;
    unsigned int                  n_layer = 0;
    std::vector<dealii::Point<2>> point;
    std::vector<unsigned int>     component;
    std::vector<std::uint8_t>     at_boundary;
    std::vector<unsigned int>     real_position; ///< per particle: its index among the real ones
    /// per particle of an FE cell: the expansion of its 2 components over the unknowns
    std::vector<std::array<Expansion, 2>> interpolation;
    /// per DoF of the FE and layer cells: its expansion over the unknowns
    std::vector<Expansion>       dof_expansion;
    dealii::SparsityPattern      pattern;
    dealii::SparseMatrix<double> stiffness;
  };
} // namespace pdfe::coupling
