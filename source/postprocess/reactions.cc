// The reaction force of every support (doc/theory.md §9): R = K q - f on its
// held rows of the system the solver solved, the force the support exerts on
// the body [N], per component and load state; and by how much the reactions
// and the load fail to balance.
#include <pdfe/postprocess/interface.h>
#include <pdfe/solvers/solver.h>

#include <algorithm>
#include <limits>
#include <ostream>
#include <sstream>

namespace pdfe::postprocess
{
  namespace
  {
    /// The column of the imbalance.
    const std::string imbalance_column = "reaction_imbalance";

    class Reactions : public Interface
    {
    public:
      explicit Reactions(const Context &context_)
        : context(context_)
      {}

      bool
      needed() const override
      {
        return !context.scene.loads.displacements.empty();
      }

      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> names;
        for (const auto &load : context.scene.loads.displacements)
          for (const char *c : {"x", "y"})
            names.push_back(std::string("reaction_") + c + "(" + load.description() + ")");
        names.push_back(imbalance_column);
        return names;
      }

      std::vector<double>
      execute(const State &state) override
      {
        if (state.solver == nullptr)
          {
            // the run ended before its first state, and its solver is gone:
            // every system's reaction is 0 unloaded; another is not known
            const auto &u = state.displacement;
            const bool  unloaded =
              state.load_factor == 0 && std::all_of(u.begin(), u.end(), [](double v) { return v == 0; });
            return std::vector<double>(columns().size(), unloaded ? 0. : std::numeric_limits<double>::quiet_NaN());
          }
        const Reaction      r = state.solver->reaction(state.body, state.displacement, state.load_factor);
        std::vector<double> values;
        for (const auto &support : r.supports)
          values.insert(values.end(), support.begin(), support.end());
        values.push_back(r.imbalance());
        unconserved.push_back(r.unconserved());
        return values;
      }

      void
      summarize(const io::Table &history, const State &, io::JsonObject &summary) const override
      {
        const auto names = columns();
        for (std::size_t k = 0; k + 1 < names.size(); k += 2)
          summary.set(names[k].substr(0, 8) + names[k].substr(10), // "reaction(y=min)": [R_x, R_y]
                      std::vector<double>{column(history, names[k]).back(), column(history, names[k + 1]).back()});
        summary.set(imbalance_column, largest_imbalance(history));
      }

      void
      write_files(const io::Table &history, const State &, const std::string &, std::ostream &log) const override
      {
        log << "  reactions: " << balance(history) << "\n";
      }

    private:
      const Context context;
      /**
       * Reaction::unconserved() of each state execute() saw: the last rows
       * of the history (a restarted run's earlier rows are not among them)
       */
      std::vector<double> unconserved;

      /// Per row of @p history: whether it counts, as a state in equilibrium (every row when none is).
      static std::vector<bool>
      counted(const io::Table &history)
      {
        const auto        equilibrium = column(history, "equilibrium");
        const bool        any         = std::count(equilibrium.begin(), equilibrium.end(), 1.) > 0;
        std::vector<bool> counts;
        for (const double e : equilibrium)
          counts.push_back(e == 1 || !any);
        return counts;
      }

      /// The largest imbalance over the states counted().
      static double
      largest_imbalance(const io::Table &history)
      {
        const auto imbalance = column(history, imbalance_column);
        const auto counts    = counted(history);
        double     largest   = 0;
        for (std::size_t k = 0; k < imbalance.size() && k < counts.size(); ++k)
          if (counts[k])
            largest = std::max(largest, imbalance[k]);
        return largest;
      }

      /// The log's line on how well the reactions balance the load, and why not.
      std::string
      balance(const io::Table &history) const
      {
        const double       imbalance = largest_imbalance(history);
        std::ostringstream line;
        line << "with the load they sum to " << imbalance
             << " of the force through the body (the largest over the equilibrium states; " << imbalance_column
             << " in load_steps.csv and summary.json)";
        // the states execute() saw are the last rows of the history
        const auto counts        = counted(history);
        const auto first         = counts.size() - std::min(counts.size(), unconserved.size());
        double     not_conserved = 0;
        for (std::size_t k = first; k < counts.size(); ++k)
          if (counts[k])
            not_conserved = std::max(not_conserved, unconserved[k - first]);
        if (imbalance <= 1e-6)
          return line.str();
        line << ": they do not balance it: ";
        if (not_conserved <= 1e-6)
          return line.str() + "the free rows' residual (Solver/Tolerance) does not vanish";
        line << "the model does not conserve momentum, by up to " << not_conserved;
        if (context.scene.coupling.method == coupling::Parameters::Method::splice)
          line << " (the splice coupling, doc/theory.md §17.6)";
        else if (context.scene.peridynamics.partial_volume == pd::PartialVolume::paper)
          line << " (Peridynamics/Partial volume = paper, doc/theory.md §2: `symmetric` conserves it)";
        line << "; the free rows' residual (Solver/Tolerance) makes the rest";
        return line.str();
      }
    };
  } // namespace
} // namespace pdfe::postprocess

PDFE_REGISTER(pdfe::postprocess::PostprocessorRegistry, pdfe::postprocess::Reactions, "reactions",
              "the reaction force [N] of every prescribed-displacement boundary, and how well they balance the load")
