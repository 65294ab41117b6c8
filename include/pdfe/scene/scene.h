#pragma once

#include <pdfe/coupling/parameters.h>
#include <pdfe/fe/elasticity.h>
#include <pdfe/mesh/mesh.h>
#include <pdfe/pd/fracture_parameters.h>
#include <pdfe/pd/parameters.h>
#include <pdfe/scene/entries.h>
#include <pdfe/scene/loads.h>
#include <pdfe/scene/material.h>
#include <pdfe/solvers/parameters.h>

#include <deal.II/base/point.h>

#include <string>
#include <vector>

namespace pdfe::scene
{
  /// What is written, and where (subsection "Output").
  struct Output
  {
    std::string                         directory;            ///< absolute; default: ./NAME, the scene's name
    bool                                hdf5  = false;        ///< HDF5 + XDMF instead of VTU + PVD
    bool                                plots = true;         ///< Output/Plots: PNG plots of the curves
    std::vector<mesh::BoundarySelector> edge_profiles;        ///< edges for the Fig. 6 profiles
    std::string                         edge_profiles_origin; ///< where they came from ("default: ..." if not set)
    /// field frames of a load protocol: 0 = the final state only, N = every N-th step
    unsigned int        frame_interval = 0;
    std::vector<double> damage_maps;             ///< load factors of the PNG damage maps
    unsigned int        checkpoint_interval = 0; ///< load steps between checkpoints; 0 = none
    double              progress_interval   = 5; ///< seconds between progress lines in a load step

    /// Declares the entries of the subsection Output.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// @p names: the boundary names of the mesh file, usable as selectors
    void
    parse_parameters(Entries &entries, const mesh::BoundaryNames &names = {});
  };

  /// Derived figures (subsection "Postprocessing").
  struct Postprocessing
  {
    std::vector<dealii::Point<2>> stress_points;                   ///< where sigma_yy / sigma is reported
    double                        nominal_stress          = 0;     ///< sigma [Pa]; 0 = no concentration
    bool                          has_expected_crack_line = false; ///< whether Expected crack line is given
    double                        expected_crack_line     = 0;     ///< y_expected of (26) [m]
    /// the boundary whose layer gives the macroscopic stress and strain (27)-(28)
    std::vector<mesh::BoundarySelector> stress_strain_boundary; ///< empty or one

    /// Declares the entries of the subsection Postprocessing.
    static void
    declare_parameters(dealii::ParameterHandler &prm);
    /// Reads and checks the entries of the subsection Postprocessing.
    void
    parse_parameters(Entries &entries, const mesh::BoundaryNames &names = {});
  };

  /// Everything a scene file says: what to build and what to compute.
  struct Scene
  {
    std::string            name;           ///< names the output folder
    std::string            file;           ///< the scene file; empty for the built-in scene
    mesh::Parameters       mesh;           ///< Mesh
    Material               material;       ///< Material
    pd::Parameters         peridynamics;   ///< Peridynamics
    pd::FractureParameters fracture;       ///< Fracture
    Loads                  loads;          ///< Loads
    solvers::Parameters    solver;         ///< Solver
    solvers::Loading       loading;        ///< Loading
    fe::Parameters         fe_reference;   ///< FE reference
    coupling::Parameters   coupling;       ///< Coupling
    Output                 output;         ///< Output
    Postprocessing         postprocessing; ///< Postprocessing
    /// every entry's value after the file and the overrides, as a parameter file
    std::string effective_parameters;
  };

  /// Declares every entry of a scene, with defaults and help.
  void
  declare_parameters(dealii::ParameterHandler &prm);

  /**
   * Reads a scene: the file @p file (or the built-in default scene when empty),
   * then the command-line overrides "Section/Entry=value", then checks every
   * value. @p output_directory, when not empty, replaces Output/Directory.
   * Throws InputError with a one-line message on any bad input.
   */
  Scene
  read_scene(const std::string &file, const std::vector<std::string> &overrides, const std::string &output_directory);

  /// The built-in default scene: B2 (plate with a hole, brittle), locally refined mesh, m = 3.
  extern const char *const default_scene;
} // namespace pdfe::scene
