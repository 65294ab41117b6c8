// The crack of every state (doc/theory.md §9): its path, tip and the
// deviation (26) from the expected line.
//
// The path is the set of midpoints of the broken force-carrying bonds that
// are short (at most 1.5 times the shortest bond of either particle): each
// lies within about one particle spacing of the crack, and a specimen
// broken in two has its whole crack, whatever damage its particles show
// (on a square grid a full separation leaves D = 0.38 .. 0.62). The tip is
// the path point farthest from the crack origin (the start of the first
// pre-crack, else the body's centroid). Without a crack the tip is NaN
// (null in summary.json), never a coordinate.
#include <pdfe/io/tables.h>
#include <pdfe/pd/bonds.h>
#include <pdfe/postprocess/interface.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <ostream>

namespace pdfe::postprocess
{
  namespace
  {
    class Crack : public Interface
    {
    public:
      explicit Crack(const Context &context_)
        : context(context_)
      {}

      bool
      needed() const override
      {
        return context.scene.fracture.enabled;
      }

      std::vector<std::string>
      columns() const override
      {
        std::vector<std::string> c{"tip_x", "tip_y", "crack_x_min", "crack_x_max"};
        if (context.scene.postprocessing.has_expected_crack_line)
          c.push_back("crack_deviation");
        return c;
      }

      std::vector<double>
      execute(const State &state) override
      {
        const auto          path = crack_path(state.body);
        const double        nan  = std::numeric_limits<double>::quiet_NaN();
        std::vector<double> v{nan, nan, nan, nan};
        double              farthest = -1;
        const auto          o        = origin(state.body.model);
        for (const auto &p : path)
          {
            if (o.distance(p) > farthest)
              {
                farthest = o.distance(p);
                v[0]     = p[0];
                v[1]     = p[1];
              }
            v[2] = std::isnan(v[2]) ? p[0] : std::min(v[2], p[0]);
            v[3] = std::isnan(v[3]) ? p[0] : std::max(v[3], p[0]);
          }
        if (context.scene.postprocessing.has_expected_crack_line)
          v.push_back(deviation(state.body.model));
        return v;
      }

      void
      summarize(const io::Table &history, const State &, io::JsonObject &summary) const override
      {
        summary.set("crack_tip_x", column(history, "tip_x").back());
        summary.set("crack_tip_y", column(history, "tip_y").back());
        summary.set("crack_x_min", column(history, "crack_x_min").back());
        summary.set("crack_x_max", column(history, "crack_x_max").back());
        if (context.scene.postprocessing.has_expected_crack_line)
          summary.set("crack_deviation", column(history, "crack_deviation").back());
      }

      void
      write_files(const io::Table &history, const State &last, const std::string &folder,
                  std::ostream &log) const override
      {
        io::Table table;
        table.columns = {"x", "y"};
        for (const auto &p : crack_path(last.body))
          table.rows.push_back({p[0], p[1]});
        std::sort(table.rows.begin(), table.rows.end());
        table.write_csv(folder + "/crack_path.csv");
        if (!context.scene.output.plots || history.rows.empty())
          return;
        const std::string why =
          io::plot_csv(folder + "/load_steps.csv", folder + "/crack_tip.png", "crack-tip trajectory", "x [m]", "y [m]",
                       {{column_number(history, "tip_x"), column_number(history, "tip_y"), "tip", "linespoints"}});
        if (!why.empty())
          log << "  (no crack-tip plot: " << why << ")\n";
      }

    private:
      const Context context;

      dealii::Point<2>
      origin(const pd::Model &m) const
      {
        if (!context.scene.fracture.pre_cracks.empty())
          return context.scene.fracture.pre_cracks.front().front();
        dealii::Point<2> c;
        double           volume = 0;
        for (unsigned int i = 0; i < m.particles.size(); ++i)
          {
            c += m.particles.volume[i] * dealii::Point<2>(m.particles.position[2 * i], m.particles.position[2 * i + 1]);
            volume += m.particles.volume[i];
          }
        return c / volume;
      }

      /// The midpoints of the short broken force-carrying bonds.
      static std::vector<dealii::Point<2>>
      crack_path(const pd::LoadedBody &body)
      {
        const auto                   &m = body.model;
        const auto                   &x = m.particles.position;
        std::vector<dealii::Point<2>> path;
        if (body.crack_bonds.empty())
          return path;
        const auto shortest = [&](const unsigned int i) {
          double s = std::numeric_limits<double>::max();
          for (std::size_t b = m.family.offsets[i]; b < m.family.offsets[i + 1]; ++b)
            s = std::min(s, pd::reference_length(x, i, m.family.neighbours[b]));
          return s;
        };
        for (const std::size_t b : body.crack_bonds)
          {
            const unsigned int i = m.family.owner(b);
            const unsigned int j = m.family.neighbours[b];
            if (pd::reference_length(x, i, j) <= 1.5 * std::min(shortest(i), shortest(j)))
              path.emplace_back((x[2 * i] + x[2 * j]) / 2, (x[2 * i + 1] + x[2 * j + 1]) / 2);
          }
        return path;
      }

      /// (26): the mean distance of the damaged particles from the expected line.
      double
      deviation(const pd::Model &m) const
      {
        const auto   d        = pd::damage(m.particles, m.family, m.bonds);
        double       sum      = 0;
        unsigned int n_damage = 0;
        for (unsigned int i = 0; i < m.particles.size(); ++i)
          if (d[i] > 0)
            {
              sum += std::abs(m.particles.position[2 * i + 1] - context.scene.postprocessing.expected_crack_line);
              ++n_damage;
            }
        return n_damage > 0 ? sum / n_damage : 0.;
      }
    };
  } // namespace
} // namespace pdfe::postprocess

PDFE_REGISTER(pdfe::postprocess::PostprocessorRegistry, pdfe::postprocess::Crack, "crack",
              "crack path, tip and extent from the broken bonds; the deviation (26) from the expected line")
