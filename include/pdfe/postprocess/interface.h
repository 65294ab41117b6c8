#pragma once

#include <pdfe/base/registry.h>
#include <pdfe/io/json.h>
#include <pdfe/io/tables.h>
#include <pdfe/pd/loaded_body.h>
#include <pdfe/scene/scene.h>

#include <deal.II/grid/tria.h>

#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace pdfe::solvers
{
  class QuasiStaticSolver;
} // namespace pdfe::solvers

namespace pdfe::postprocess
{
  /// What a postprocessor is made from: the scene and the PD model of the run.
  struct Context
  {
    const scene::Scene             &scene; ///< the scene of the run
    const dealii::Triangulation<2> &tria;  ///< its mesh
    const pd::Model                &model; ///< its PD model
  };

  /// One state of the load history, as a postprocessor sees it.
  struct State
  {
    const pd::LoadedBody      &body;         ///< the loaded body (broken bonds, pieces)
    const std::vector<double> &displacement; ///< 2 per particle [m]
    double                     load_factor;  ///< of the step
    /// the solver whose state it is (its reaction(), doc/theory.md §9); null once the solver is gone
    const solvers::QuasiStaticSolver *solver = nullptr;
  };

  /**
   * A figure of the load history (as ASPECT's postprocessors): each adds
   * its columns to every row of the load history (load_steps.csv), keys to
   * summary.json, and may write files at the end. Each registers itself in
   * its own file under source/postprocess/; it runs only for a scene that
   * needs it (needed()), so its constructor only keeps what it is given.
   */
  class Interface
  {
  public:
    virtual ~Interface() = default;

    /// Whether the scene needs this figure (a crack measure only with fracture, ...).
    virtual bool
    needed() const
    {
      return true;
    }

    /// The names of the columns it adds to the load history.
    virtual std::vector<std::string>
    columns() const = 0;

    /// The values of its columns at @p state.
    virtual std::vector<double>
    execute(const State &state) = 0;

    /**
     * Its keys of summary.json, from the whole @p history (the rows whose
     * `equilibrium` column is 1 are equilibrium states) and the last state.
     */
    virtual void
    summarize(const io::Table &history, const State &last, io::JsonObject &summary) const = 0;

    /// Its files in @p folder at the end of the run (none by default).
    virtual void
    write_files(const io::Table &history, const State &last, const std::string &folder, std::ostream &log) const;
  };

  /// The postprocessors.
  using PostprocessorRegistry = Registry<Interface, const Context &>;

  /// The postprocessors that the scene of @p context needs, in name order.
  std::vector<std::unique_ptr<Interface>>
  make_postprocessors(const Context &context);

  /// The 1-based number of column @p name of @p history, as gnuplot counts.
  unsigned int
  column_number(const io::Table &history, const std::string &name);

  /// The values of column @p name of @p history (empty when it has none).
  std::vector<double>
  column(const io::Table &history, const std::string &name);
} // namespace pdfe::postprocess

PDFE_DECLARE_REGISTRY(pdfe::Registry<pdfe::postprocess::Interface, const pdfe::postprocess::Context &>)
