// What a run writes: the output folder, fields and frames, damage maps, edge
// profiles, the load history and the summary; every file whole or not at all.
#include <pdfe/base/exceptions.h>
#include <pdfe/base/memory.h>
#include <pdfe/base/messages.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/fe/stress_postprocessor.h>
#include <pdfe/io/files.h>
#include <pdfe/io/manifest.h>
#include <pdfe/io/tables.h>
#include <pdfe/coupling/hybrid.h>
#include <pdfe/fe/fe_values.h>
#include <pdfe/simulator/simulator.h>

#include <deal.II/base/data_out_base.h>
#include <deal.II/base/multithread_info.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/numerics/data_out.h>

#include <sys/file.h>
#include <zlib.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdint>
#include <deque>
#include <cstdio>
#include <fcntl.h>
#include <filesystem>
#include <functional>
#include <map>
#include <ostream>
#include <sstream>
#include <unistd.h>

namespace pdfe::simulator
{
  namespace
  {
    /// The compression of every VTU file (frames are written every step), and zlib's level for it.
    constexpr auto vtu_compression = dealii::DataOutBase::VtkFlags::best_speed;
    constexpr int  vtu_zlib_level  = Z_BEST_SPEED;

    /**
     * VTU without a time stamp (the same run gives the same bytes); with
     * @p lagrange_cells a patch of degree p is one VTK Lagrange cell of
     * degree p, not p x p linear cells.
     */
    void
    set_vtu_flags(dealii::DataOut<2> &out, const bool lagrange_cells = false)
    {
      dealii::DataOutBase::VtkFlags flags;
      flags.print_date_and_time      = false;
      flags.compression_level        = vtu_compression;
      flags.write_higher_order_cells = lagrange_cells;
      out.set_flags(flags);
    }

    /**
     * What a VTU file carries beyond deal.II's DataOut, which writes every
     * array as point data: per-cell arrays as VTK CellData, the state as
     * FieldData, and which point array is the active vector (ParaView's Warp
     * By Vector takes it at once).
     */
    struct VtuExtras
    {
      /// name, value per active cell (by active cell index); a deque keeps them in place for DataOut (HDF5)
      std::deque<std::pair<std::string, dealii::Vector<double>>> cell_data;
      /// name, value: one number each
      std::vector<std::pair<std::string, double>> field_data;
      /// the point array that is the active vector, or none
      std::string vector;
      /// patches as VTK Lagrange cells (set_vtu_flags)
      bool lagrange_cells = false;
    };

    /// A state of the load history as field data: its step, load factor and whether it is an equilibrium (1 or 0).
    std::vector<std::pair<std::string, double>>
    state_field_data(const std::vector<double> &row)
    {
      return {{"step", row[0]}, {"load_factor", row[1]}, {"equilibrium", row[3]}};
    }

    /**
     * @p values [begin, end) as a DataArray of deal.II's binary VTU
     * (vtkZLibDataCompressor): a UInt32 header {1 block, size, size,
     * compressed size} and the zlib-compressed Float64 values, each in base64.
     */
    std::string
    binary_data_array(const std::string &name, const dealii::Vector<double> &values, const std::size_t begin,
                      const std::size_t end)
    {
      const uLong                size            = (end - begin) * sizeof(double);
      uLongf                     compressed_size = compressBound(size);
      std::vector<unsigned char> compressed(compressed_size);
      if (compress2(compressed.data(), &compressed_size, reinterpret_cast<const Bytef *>(values.begin() + begin), size,
                    vtu_zlib_level) != Z_OK)
        throw std::runtime_error("zlib cannot compress the cell data '" + name + "'");
      compressed.resize(compressed_size);
      const std::uint32_t header[4] = {1, static_cast<std::uint32_t>(size), static_cast<std::uint32_t>(size),
                                       static_cast<std::uint32_t>(compressed_size)};
      const auto         *bytes     = reinterpret_cast<const unsigned char *>(header);
      return "    <DataArray type=\"Float64\" Name=\"" + name + "\" format=\"binary\">\n" +
             dealii::Utilities::encode_base64({bytes, bytes + sizeof(header)}) +
             dealii::Utilities::encode_base64(compressed) + "\n    </DataArray>\n";
    }

    /**
     * deal.II's VTU @p text of the cells [begin, end) of a mesh with @p
     * extras: the cell data of those cells, the active vector, and (for the
     * first piece, begin = 0) the field data.
     */
    std::string
    with_extras(std::string text, const VtuExtras &extras, const std::size_t begin, const std::size_t end)
    {
      const auto fail = [&](const std::string &what) {
        return std::logic_error("VTU of cells " + std::to_string(begin) + " to " + std::to_string(end) + ": " + what);
      };
      if (text.find("NumberOfCells=\"" + std::to_string(end - begin) + "\"") == std::string::npos)
        throw fail("deal.II wrote another number of cells");
      if (!extras.vector.empty())
        {
          const std::string tag = "<PointData Scalars=\"scalars\">";
          const std::size_t at  = text.find(tag);
          if (at == std::string::npos)
            throw fail("no " + tag);
          text.replace(at, tag.size(), "<PointData Vectors=\"" + extras.vector + "\">");
        }
      if (!extras.cell_data.empty())
        {
          std::string block = "  <CellData>\n";
          for (const auto &[name, values] : extras.cell_data)
            block += binary_data_array(name, values, begin, end);
          const std::size_t at = text.rfind(" </Piece>");
          if (at == std::string::npos)
            throw fail("no </Piece>");
          text.insert(at, block + "  </CellData>\n");
        }
      if (begin == 0 && !extras.field_data.empty())
        {
          std::string block = "<FieldData>\n";
          for (const auto &[name, value] : extras.field_data)
            {
              char       number[32];
              const auto end_of = std::to_chars(number, number + sizeof(number), value).ptr; // shortest round trip
              block += "  <DataArray type=\"Float64\" Name=\"" + name + "\" NumberOfTuples=\"1\" format=\"ascii\">" +
                       std::string(number, end_of) + "</DataArray>\n";
            }
          const std::string open = "<UnstructuredGrid>\n";
          const std::size_t at   = text.find(open);
          if (at == std::string::npos)
            throw fail("no " + open);
          text.insert(at + open.size(), block + "</FieldData>\n");
        }
      return text;
    }

    /// Cells per piece of a VTU file (write_vtu_in_pieces); a fixed number, so the bytes do not depend on threads.
    constexpr unsigned int vtu_piece_cells = 1u << 16;

    /**
     * @p data_out with @p extras as one VTU file, its patches built (@p
     * build: a DataOut::build_patches) and written for at most
     * vtu_piece_cells cells of @p tria at a time, as consecutive <Piece>s of
     * one UnstructuredGrid: the patches and the compressed arrays of one piece
     * are held at a time, not of the whole mesh (doc/theory.md §15,
     * benchmarks/memory). A mesh of one piece without extras gives deal.II's
     * write_vtu bytes.
     */
    void
    write_vtu_in_pieces(dealii::DataOut<2> &data_out, const dealii::Triangulation<2> &tria,
                        const std::function<void()> &build, const VtuExtras &extras, std::ostream &out)
    {
      for (const auto &[name, values] : extras.cell_data)
        if (values.size() != tria.n_active_cells())
          throw std::logic_error("write_vtu_in_pieces: " + std::to_string(values.size()) + " values of '" + name +
                                 "' for " + std::to_string(tria.n_active_cells()) + " cells");
      set_vtu_flags(data_out, extras.lagrange_cells);
      using cell_iterator = dealii::Triangulation<2>::cell_iterator;
      std::vector<dealii::Triangulation<2>::active_cell_iterator> first;
      for (const auto &cell : tria.active_cell_iterators())
        if (cell->active_cell_index() % vtu_piece_cells == 0)
          first.push_back(cell);
      const std::string open = "<UnstructuredGrid>\n", close = "</UnstructuredGrid>";
      for (std::size_t p = 0; p < first.size(); ++p)
        {
          const auto end = p + 1 < first.size() ? first[p + 1] : tria.end_active(tria.n_levels() - 1);
          // (by value: data_out keeps the selection after this function)
          data_out.set_cell_selection(
            [begin = first[p]](const dealii::Triangulation<2> &) -> cell_iterator { return begin; },
            [end](const dealii::Triangulation<2> &t, const cell_iterator &cell) -> cell_iterator {
              const auto next = std::next(dealii::Triangulation<2>::active_cell_iterator(cell));
              return next == end ? t.end() : cell_iterator(next);
            });
          build();
          std::ostringstream piece;
          data_out.write_vtu(piece);
          // the patches are the cells in their order, that of the active cell index
          const std::string text  = with_extras(piece.str(), extras, p * vtu_piece_cells,
                                                std::min<std::size_t>((p + 1) * vtu_piece_cells, tria.n_active_cells()));
          const std::size_t begin = text.find(open), finish = text.rfind(close);
          if (begin == std::string::npos || finish == std::string::npos)
            throw std::logic_error("write_vtu_in_pieces: no UnstructuredGrid in deal.II's VTU");
          // the header, <UnstructuredGrid> and the field data from the first piece, the closing tags from the last
          const std::size_t from = p == 0 ? 0 : begin + open.size();
          out << text.substr(from, (p + 1 == first.size() ? text.size() : finish) - from);
        }
    }

    /**
     * Writes `stem.vtu` (in pieces) + `stem.pvd` (@p series: the frames), or
     * `stem.h5` + `stem.xdmf` (patches of the whole mesh at once; every array
     * as point data, @p extras' cell data constant over each cell), the
     * patches of @p data_out built by @p build.
     */
    void
    write_field_files(dealii::DataOut<2> &data_out, VtuExtras &extras, const dealii::Triangulation<2> &tria,
                      const std::function<void()> &build, const std::string &folder, const std::string &stem,
                      const bool hdf5, const std::vector<std::pair<double, std::string>> &series = {})
    {
      const std::string base = folder + "/" + stem;
      if (!hdf5)
        {
          io::write_atomically(base + ".vtu",
                               [&](std::ostream &out) { write_vtu_in_pieces(data_out, tria, build, extras, out); });
          io::write_atomically(base + ".pvd", [&](std::ostream &out) {
            dealii::DataOutBase::write_pvd_record(
              out, series.empty() ? std::vector<std::pair<double, std::string>>{{0., stem + ".vtu"}} : series);
          });
          return;
        }
      for (const auto &[name, values] : extras.cell_data)
        data_out.add_data_vector(values, name, dealii::DataOut<2>::type_cell_data);
      build();
      io::note_written(base + ".h5");
      io::note_written(base + ".xdmf");
      // each cell with its own vertices: merged ones would carry one cell's
      // value of a field that jumps between cells (a particle's damage, the FE stress)
      dealii::DataOutBase::DataOutFilter filter(dealii::DataOutBase::DataOutFilterFlags(false, true));
      data_out.write_filtered_data(filter);
      data_out.write_hdf5_parallel(filter, base + ".h5.tmp", MPI_COMM_SELF);
      if (std::rename((base + ".h5.tmp").c_str(), (base + ".h5").c_str()) != 0)
        throw std::runtime_error("cannot rename '" + base + ".h5.tmp'");
      const auto entry = data_out.create_xdmf_entry(filter, stem + ".h5", 0., MPI_COMM_SELF);
      data_out.write_xdmf_file({entry}, base + ".xdmf.tmp", MPI_COMM_SELF);
      if (std::rename((base + ".xdmf.tmp").c_str(), (base + ".xdmf").c_str()) != 0)
        throw std::runtime_error("cannot rename '" + base + ".xdmf.tmp'");
    }

    /// Component @p c of a particle field with @p stride values per particle, in cell order.
    dealii::Vector<double>
    cell_field(const pd::Particles &particles, const std::vector<double> &values, const unsigned int stride,
               const unsigned int c)
    {
      dealii::Vector<double> v(particles.size());
      for (unsigned int i = 0; i < particles.size(); ++i)
        v[particles.cell[i]] = values[stride * i + c];
      return v;
    }

    /// The PD particle fields as cell data: u_x, u_y, and @p damage (doc/theory.md eq. 16).
    void
    add_particle_fields(VtuExtras &extras, const pd::Particles &particles, const std::vector<double> &u,
                        const std::vector<double> &damage)
    {
      extras.cell_data.emplace_back("pd_u_x", cell_field(particles, u, 2, 0));
      extras.cell_data.emplace_back("pd_u_y", cell_field(particles, u, 2, 1));
      extras.cell_data.emplace_back("pd_damage", cell_field(particles, damage, 1, 0));
    }

    /**
     * The PD fields averaged to the vertices (doc/theory.md §8): the
     * displacement @p u (the active vector) on @p vectors' DoFHandler, its
     * stress @p stress, and the damage @p damage on @p scalars' one. They and
     * @p stress must outlive @p out's patches.
     */
    void
    add_nodal_fields(dealii::DataOut<2> &out, VtuExtras &extras, const coupling::NodeAveraging &vectors,
                     const dealii::Vector<double> &u, const fe::StressPostprocessor &stress,
                     const coupling::NodeAveraging &scalars, const dealii::Vector<double> &damage)
    {
      out.add_data_vector(vectors.dof_handler(), u, std::vector<std::string>(2, "pd_nodal_displacement"),
                          std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
                            2, dealii::DataComponentInterpretation::component_is_part_of_vector));
      out.add_data_vector(vectors.dof_handler(), u, stress);
      out.add_data_vector(scalars.dof_handler(), damage, "pd_nodal_damage");
      extras.vector = "pd_nodal_displacement";
    }

    /**
     * The hybrid's cell data on the PD mesh @p tria of @p model: which model
     * each cell has, the load factor of its switch (adaptive), the switching
     * indicator, one stress per cell (the FE field's in FE cells, that of the
     * node-averaged PD displacement @p nodal_u on @p averaging's DoFHandler
     * in PD cells; none given: the FE field's everywhere).
     */
    void
    add_hybrid_fields(VtuExtras &extras, const coupling::HybridSolver &hybrid, const scene::Scene &scene,
                      const pd::Model &model, const dealii::Triangulation<2> &tria,
                      const coupling::NodeAveraging *averaging, const dealii::Vector<double> &nodal_u)
    {
      // 0 FE, 1 ghost (an FE cell whose particle is in a real particle's family), 2 layer, 3 PD
      const auto &kind = hybrid.system().cell_model();
      extras.cell_data.emplace_back("model", dealii::Vector<double>(kind.begin(), kind.end()));
      if (scene.coupling.adaptive)
        {
          // the load factor at which each cell became PD (0: from the start, -1: FE)
          const auto &at = hybrid.switch_factors();
          extras.cell_data.emplace_back("switch_load_factor", dealii::Vector<double>(at.begin(), at.end()));
        }
      // the switching indicator (doc/theory.md §17.8): max(eps_1, 0) / s0 in FE cells
      if (scene.fracture.enabled && model.critical_stretch > 0)
        {
          const auto largest = hybrid.system().fe_principal_strain(hybrid.unknowns());
          extras.cell_data.emplace_back("fe_strain_over_s0", dealii::Vector<double>(largest.begin(), largest.end()));
          extras.cell_data.back().second /= model.critical_stretch;
        }
      // one stress per cell: the FE field's in FE cells, the PD node averages' in PD cells
      std::vector<dealii::SymmetricTensor<2, 2>> strain = hybrid.system().fe_strain(hybrid.unknowns());
      if (averaging != nullptr && nodal_u.size() > 0)
        {
          const auto &q1 = averaging->dof_handler();
          auto values = std::make_unique<dealii::FEValues<2>>(averaging->mapping(), q1.get_fe(), dealii::QMidpoint<2>(),
                                                              dealii::update_gradients);
          const dealii::FEValuesExtractors::Vector   u(0);
          std::vector<dealii::SymmetricTensor<2, 2>> eps(1);
          for (const auto &cell : q1.active_cell_iterators())
            if (const auto k = cell->active_cell_index(); kind[k] >= 2)
              {
                fe::reinit_afresh(values, cell);
                (*values)[u].get_function_symmetric_gradients(nodal_u, eps);
                strain[k] = eps[0];
              }
        }
      const unsigned int component[3][2] = {{0, 0}, {1, 1}, {0, 1}};
      for (unsigned int c = 0; c < 3; ++c)
        {
          dealii::Vector<double> stress(tria.n_active_cells());
          for (unsigned int k = 0; k < tria.n_active_cells(); ++k)
            stress[k] = fe::stress(scene.material, strain[k])[component[c][0]][component[c][1]];
          extras.cell_data.emplace_back(std::array{"stress_xx", "stress_yy", "stress_xy"}[c], std::move(stress));
        }
    }

    std::string
    file_name_of(const mesh::BoundarySelector &selector)
    {
      std::string name;
      for (const char c : selector.description())
        name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';
      return name;
    }

    /**
     * Whether @p name (relative to the output folder) is one a run may write
     * there, or its temporary "NAME.tmp"; "frames/" is the folder of the
     * frames. A file at such a name that the folder's manifest does not list
     * is the user's: the folder is refused (io::Manifest).
     */
    bool
    written_by_pdfe(std::string name)
    {
      if (name == "frames/")
        return true;
      if (name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0)
        name.resize(name.size() - 4);
      const auto ends_with = [&](const char *end) {
        const std::size_t n = std::char_traits<char>::length(end);
        return name.size() > n && name.compare(name.size() - n, n, end) == 0;
      };
      if (name.rfind("frames/fields_", 0) == 0)
        return name.find('/', 7) == std::string::npos && ends_with(".vtu");
      if (name.find('/') != std::string::npos)
        return false;
      static const char *const fixed[] = {"summary.json",      "parameters.prm",   "load_steps.csv",
                                          "crack_path.csv",    "fields.vtu",       "fields.pvd",
                                          "fields.h5",         "fields.xdmf",      "fe_reference.vtu",
                                          "fe_reference.pvd",  "fe_reference.h5",  "fe_reference.xdmf",
                                          "stress_strain.png", "stress_strain.gp", "crack_tip.png",
                                          "crack_tip.gp",      "checkpoint.h5"};
      if (std::find(std::begin(fixed), std::end(fixed), name) != std::end(fixed))
        return true;
      return (name.rfind("damage_map_", 0) == 0 || name.rfind("profile_", 0) == 0) &&
             (ends_with(".csv") || ends_with(".png") || ends_with(".gp"));
    }

    /**
     * @p build (DataOut::build_patches) on one thread, cell after cell:
     * FEValues takes the mapping data of a cell that is a translate of the
     * one before from that one, and on threads which cell came before
     * varies, and with it the last bit of a stress (doc/theory.md §18.2).
     */
    void
    in_cell_order(const std::function<void()> &build)
    {
      const unsigned int threads = dealii::MultithreadInfo::n_threads();
      dealii::MultithreadInfo::set_thread_limit(1);
      try
        {
          build();
        }
      catch (...)
        {
          dealii::MultithreadInfo::set_thread_limit(threads);
          throw;
        }
      dealii::MultithreadInfo::set_thread_limit(threads);
    }

    /// An exclusive lock on the output folder: the open descriptor that holds it.
    int
    lock_folder(const std::string &folder)
    {
      const std::string path = folder + "/.pdfe.lock";
      const int         fd   = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0644);
      if (fd < 0)
        throw InputError("output directory '" + folder + "' cannot be written");
      if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
        {
          ::close(fd);
          throw InputError("output directory '" + folder + "' is in use by another pdfe run");
        }
      return fd;
    }
  } // namespace

  void
  Simulator::prepare_output_folder()
  {
    const std::string &folder = scene.output.directory;
    // a file of the user's where pdfe would write: refused before anything is written
    io::Manifest::check_folder(folder, written_by_pdfe);
    io::create_directory(folder);
    folder_lock = lock_folder(folder);
    // a new run removes what a previous run wrote there (its manifest), and
    // nothing else; a restart continues its folder, or continues into a new
    // one with copies of what it wrote (frames, damage maps)
    manifest = std::make_unique<io::Manifest>(folder, written_by_pdfe);
    std::error_code ec;
    const bool      in_place = !restart_folder.empty() && std::filesystem::equivalent(restart_folder, folder, ec);
    if (!in_place)
      manifest->remove_listed();
    if (!restart_folder.empty() && !in_place)
      manifest->copy_listed_files_of(restart_folder);
    io::write_atomically(folder + "/parameters.prm", [&](std::ostream &out) { out << scene.effective_parameters; });
    folder_ready = true;
  }

  bool
  Simulator::writer() const
  {
    return dealii::Utilities::MPI::this_mpi_process(communicator) == 0;
  }

  void
  Simulator::on_writer(const std::function<void()> &write) const
  {
    if (dealii::Utilities::MPI::n_mpi_processes(communicator) == 1)
      {
        write();
        return;
      }
    // what went wrong on the writer: "i" bad input or "e" anything else, then the message
    std::string failure;
    if (writer())
      try
        {
          write();
        }
      catch (const InputError &e)
        {
          failure = std::string("i") + e.what();
        }
      catch (const std::exception &e)
        {
          failure = std::string("e") + e.what();
        }
    failure = first_message_over_ranks(failure, communicator);
    if (!failure.empty() && failure[0] == 'i')
      throw InputError(failure.substr(1));
    if (!failure.empty())
      throw std::runtime_error(failure.substr(1));
  }

  void
  Simulator::write_results()
  {
    // the peak resident memory of every rank so far [MiB]
    const double        peak = status_mib("VmHWM");
    std::vector<double> peaks(dealii::Utilities::MPI::n_mpi_processes(communicator));
    MPI_Allgather(&peak, 1, MPI_DOUBLE, peaks.data(), 1, MPI_DOUBLE, communicator);
    summary.set("peak_memory_mib", peaks);
    // on the writer, which tells every rank how it went
    if (writer())
      write_result_files();
    // (the status as a character before the reason)
    const std::string end = first_message_over_ranks(
      writer() ? std::string(1, static_cast<char>('0' + static_cast<int>(status))) + exit_reason : "", communicator);
    status      = static_cast<Status>(end[0] - '0');
    exit_reason = end.substr(1);
  }

  void
  Simulator::write_result_files()
  {
    dealii::TimerOutput::Scope t(timer, "output");
    // each part on its own, so that one failure (a full disk) does not cost the others
    const auto attempt = [&](const char *what, const std::function<void()> &write) {
      try
        {
          write();
        }
      catch (const std::exception &e)
        {
          if (status != Status::internal_error)
            {
              status      = Status::internal_error;
              exit_reason = std::string("writing ") + what + ": " + e.what();
            }
        }
    };
    if (model)
      {
        attempt("the final frame", [&] {
          if (history.rows.empty())
            record_state(0., totals.iterations, false);
          write_frame_files(true);
        });
        attempt("the load history", [&] { history.write_csv(scene.output.directory + "/load_steps.csv"); });
        const postprocess::State last{*body, displacement, history.rows.back()[1]};
        for (const auto &p : postprocessors)
          attempt("a postprocessor's files",
                  [&] { p->write_files(history, last, scene.output.directory, pcout.get_stream()); });
      }
    if (model && status == Status::stopped && scene.output.checkpoint_interval > 0)
      attempt("the checkpoint", [&] { write_checkpoint_file(); });
    attempt("the fields", [&] { write_fields(); });
    if (model && pd_nodal_displacement.size() > 0)
      attempt("the edge profiles", [&] { write_edge_profiles(); });
    attempt("summary.json", [&] { write_summary(); });
  }

  void
  Simulator::write_fields() const
  {
    const std::string &folder = scene.output.directory;
    // the PD mesh: PD particle fields as cell data, PD node averages, the FE
    // field at the particles and at the vertices
    dealii::DataOut<2> pd_out;
    pd_out.attach_triangulation(tria);
    VtuExtras                     extras;
    const fe::StressPostprocessor pd_stress(scene.material, "pd_");
    dealii::Vector<double>        fe_nodal;
    if (model)
      {
        if (!history.rows.empty())
          extras.field_data = state_field_data(history.rows.back());
        add_particle_fields(extras, model->particles, displacement,
                            pd::damage(model->particles, model->family, model->bonds));
        if (hybrid != nullptr)
          add_hybrid_fields(extras, *hybrid, scene, *model, tria, vector_averaging.get(), pd_nodal_displacement);
        if (pd_nodal_displacement.size() > 0)
          add_nodal_fields(pd_out, extras, *vector_averaging, pd_nodal_displacement, pd_stress, *scalar_averaging,
                           pd_nodal_damage);
        if (!fe_at_particles.empty())
          {
            extras.cell_data.emplace_back("fe_u_x_at_particles", cell_field(model->particles, fe_at_particles, 2, 0));
            extras.cell_data.emplace_back("fe_u_y_at_particles", cell_field(model->particles, fe_at_particles, 2, 1));

            // the FE field at the vertices of the PD mesh, in the PD gauge
            const auto &q1 = vector_averaging->dof_handler();
            std::map<unsigned int, std::pair<dealii::Point<2>, std::array<dealii::types::global_dof_index, 2>>>
              vertex_dofs;
            for (const auto &cell : q1.active_cell_iterators())
              for (const unsigned int v : cell->vertex_indices())
                vertex_dofs[cell->vertex_index(v)] = {cell->vertex(v),
                                                      {cell->vertex_dof_index(v, 0), cell->vertex_dof_index(v, 1)}};
            std::vector<dealii::Point<2>> points;
            for (const auto &[index, entry] : vertex_dofs)
              points.push_back(entry.first);
            const auto values =
              fe::displacement_at_points(fe_solver->mapping(), fe_solver->dof_handler(), fe_solver->solution(), points);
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
    write_field_files(
      pd_out, extras, tria, [&] { in_cell_order([&] { pd_out.build_patches(); }); }, folder, "fields",
      scene.output.hdf5, frames);

    if (fe_solver)
      {
        dealii::DataOut<2> fe_out;
        fe_out.attach_dof_handler(fe_solver->dof_handler());
        const fe::StressPostprocessor fe_stress(scene.material, "fe_");
        fe_out.add_data_vector(fe_solver->solution(), std::vector<std::string>(2, "fe_displacement"),
                               dealii::DataOut<2>::type_dof_data,
                               std::vector<dealii::DataComponentInterpretation::DataComponentInterpretation>(
                                 2, dealii::DataComponentInterpretation::component_is_part_of_vector));
        fe_out.add_data_vector(fe_solver->solution(), fe_stress);
        // a cell of degree p as one Lagrange cell of degree p, its inner points on the mapping's curved geometry
        VtuExtras fe_extras;
        fe_extras.vector         = "fe_displacement";
        fe_extras.lagrange_cells = true;
        write_field_files(
          fe_out, fe_extras, fe_solver->triangulation(),
          [&] {
            in_cell_order([&] {
              fe_out.build_patches(fe_solver->mapping(), scene.fe_reference.degree,
                                   dealii::DataOut<2>::curved_inner_cells);
            });
          },
          folder, "fe_reference", scene.output.hdf5);
      }
  }

  void
  Simulator::write_edge_profiles() const
  {
    const auto &q1 = vector_averaging->dof_handler();
    for (const auto &selector : edge_profiles)
      {
        // the vertices on the edge, ordered along it
        std::map<unsigned int, std::pair<dealii::Point<2>, std::array<double, 2>>> vertices;
        for (const auto &[cell, f] : selector.select(tria))
          for (const unsigned int v : cell->face(f)->vertex_indices())
            {
              const dealii::DoFHandler<2>::active_cell_iterator dof_cell(&tria, cell->level(), cell->index(), &q1);
              std::array<double, 2>                             u;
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
        table.columns = {"x", "y", "pd_u_x", "pd_u_y"};
        for (const auto &[index, value] : vertices)
          {
            points.push_back(value.first);
            table.rows.push_back({value.first[0], value.first[1], value.second[0], value.second[1]});
          }
        if (fe_solver)
          {
            table.columns.insert(table.columns.end(), {"fe_u_x", "fe_u_y"});
            const auto fe_values =
              fe::displacement_at_points(fe_solver->mapping(), fe_solver->dof_handler(), fe_solver->solution(), points);
            for (std::size_t k = 0; k < points.size(); ++k)
              for (unsigned int c = 0; c < 2; ++c)
                table.rows[k].push_back(fe_values[k][c] - fe_rigid_motion(points[k][0], points[k][1], c));
          }
        // along the edge: by the coordinate it spans most (then by the whole row)
        std::sort(table.rows.begin(), table.rows.end(),
                  [along](const auto &a, const auto &b) { return a[along] != b[along] ? a[along] < b[along] : a < b; });
        const std::string stem = scene.output.directory + "/profile_" + file_name_of(selector);
        table.write_csv(stem + ".csv");
        if (!scene.output.plots)
          continue;
        const unsigned int     x      = along + 1; // the column of the abscissa
        std::vector<io::Curve> curves = {{x, 3, "PD u_x", "linespoints"}, {x, 4, "PD u_y", "linespoints"}};
        if (fe_solver)
          curves.insert(curves.end(), {{x, 5, "FE u_x", "lines"}, {x, 6, "FE u_y", "lines"}});
        const std::string why =
          io::plot_csv(stem + ".csv", stem + ".png", "displacement along " + selector.description(),
                       std::string(along == 0 ? "x" : "y") + " [m]", "displacement [m]", curves);
        if (!why.empty())
          pcout << "  (no plot: " << why << ")\n";
      }
  }

  void
  Simulator::write_frame(const bool last)
  {
    on_writer([&] { write_frame_files(last); });
  }

  void
  Simulator::write_frame_files(const bool last)
  {
    const auto        &row     = history.rows.back();
    const unsigned int step    = static_cast<unsigned int>(row[0]);
    const double       factor  = row[1];
    const auto        &out_dir = scene.output.directory;
    const bool         due     = last || (scene.output.frame_interval > 0 && step % scene.output.frame_interval == 0);
    if (frame_series && due && step != last_frame_step)
      {
        // the frames of the time series (over the load factor): the PD fields of
        // fields.vtu, the state (an equilibrium or not) as field data
        io::create_directory(out_dir + "/frames");
        dealii::DataOut<2> out;
        out.attach_triangulation(tria);
        VtuExtras extras;
        extras.field_data = state_field_data(row);
        const auto damage = pd::damage(model->particles, model->family, model->bonds);
        add_particle_fields(extras, model->particles, displacement, damage);
        if (hybrid != nullptr)
          {
            // 0 FE, 1 ghost, 2 layer, 3 PD, as the PD region grows (Coupling/Adaptive)
            const auto &kind = hybrid->system().cell_model();
            extras.cell_data.emplace_back("model", dealii::Vector<double>(kind.begin(), kind.end()));
          }
        make_node_averaging();
        const auto                    nodal_u      = vector_averaging->average(displacement, model->particles);
        const auto                    nodal_damage = scalar_averaging->average(damage, model->particles);
        const fe::StressPostprocessor stress(scene.material, "pd_");
        add_nodal_fields(out, extras, *vector_averaging, nodal_u, stress, *scalar_averaging, nodal_damage);
        char name[32];
        std::snprintf(name, sizeof(name), "frames/fields_%05u.vtu", step);
        io::write_atomically(out_dir + "/" + name, [&](std::ostream &o) {
          write_vtu_in_pieces(
            out, tria, [&] { in_cell_order([&] { out.build_patches(); }); }, extras, o);
        });
        frames.emplace_back(factor, name);
        last_frame_step = step;
        // the series so far, so that it is valid whenever the run ends
        if (!scene.output.hdf5)
          io::write_atomically(out_dir + "/fields.pvd",
                               [&](std::ostream &o) { dealii::DataOutBase::write_pvd_record(o, frames); });
      }

    // damage maps: the first state at or past each requested load factor, and the last
    if (!scene.fracture.enabled)
      return;
    while (!pending_maps.empty() && factor >= pending_maps.front() * (1 - 1e-12))
      {
        write_damage_map("f" + scene::to_text(pending_maps.front()));
        pending_maps.erase(pending_maps.begin());
      }
    if (last)
      write_damage_map("final");
  }

  void
  Simulator::write_damage_map(const std::string &tag) const
  {
    const auto &row = history.rows.back();
    io::Table   table;
    table.columns      = {"x", "y", "damage"};
    const auto &x      = model->particles.position;
    const auto  damage = pd::damage(model->particles, model->family, model->bonds);
    // the hybrid's PD particles (1) and FE cells (0)
    if (hybrid != nullptr)
      table.columns.push_back("pd");
    for (unsigned int i = 0; i < model->particles.size(); ++i)
      {
        table.rows.push_back({x[2 * i], x[2 * i + 1], damage[i]});
        if (hybrid != nullptr)
          table.rows.back().push_back(hybrid->pd_flags()[model->particles.cell[i]]);
      }
    const std::string stem = scene.output.directory + "/damage_map_" + tag;
    table.write_csv(stem + ".csv");
    if (!scene.output.plots)
      return;
    std::ostringstream title;
    title << "damage, load factor " << row[1] << " (" << body->broken_bonds << " bonds broken"
          << (hybrid != nullptr ? "; blue: FE" : "") << ")";
    const std::string why = io::plot_map(stem + ".csv", stem + ".png", title.str(), "damage", 1, hybrid != nullptr);
    if (!why.empty())
      pcout << "  (no damage map: " << why << ")\n";
  }
} // namespace pdfe::simulator
