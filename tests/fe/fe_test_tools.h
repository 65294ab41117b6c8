// Small builders shared by the FE tests: materials, loads, linear fields.
#pragma once

#include <pdfe/fe/elasticity.h>
#include <pdfe/mesh/boundary.h>
#include <pdfe/scene/loads.h>
#include <pdfe/scene/material.h>

#include <deal.II/base/function.h>
#include <deal.II/base/tensor.h>

#include <string>

namespace pdfe::fe::testing
{
  inline scene::Material
  make_material(const double youngs_modulus = 30e9, const double poissons_ratio = 1. / 3.,
                const double thickness = 1e-3)
  {
    scene::Material m;
    m.youngs_modulus = youngs_modulus;
    m.poissons_ratio = poissons_ratio;
    m.thickness      = thickness;
    return m;
  }

  inline scene::TractionLoad
  normal_traction(const std::string &boundary, const double sigma)
  {
    scene::TractionLoad load;
    load.where         = "test traction on " + boundary;
    load.boundary      = mesh::BoundarySelector::parse(boundary, load.where);
    load.normal        = true;
    load.normal_stress = sigma;
    return load;
  }

  inline scene::DisplacementLoad
  prescribed_displacement(const std::string &boundary, const std::string &ux, const std::string &uy)
  {
    scene::DisplacementLoad load;
    load.where      = "test displacement on " + boundary;
    load.boundary   = mesh::BoundarySelector::parse(boundary, load.where);
    load.expression = {ux, uy};
    load.compile();
    return load;
  }

  inline fe::Parameters
  make_parameters(const unsigned int degree, const unsigned int refinements, const double tolerance = 1e-12)
  {
    fe::Parameters p;
    p.degree      = degree;
    p.refinements = refinements;
    p.tolerance   = tolerance;
    return p;
  }

  /// u(x) = A x + b, as a deal.II function with two components.
  class LinearField : public dealii::Function<2>
  {
  public:
    LinearField(const dealii::Tensor<2, 2> &A, const dealii::Tensor<1, 2> &b)
      : dealii::Function<2>(2)
      , A(A)
      , b(b)
    {}

    dealii::Tensor<1, 2>
    at(const dealii::Point<2> &x) const
    {
      return A * x + b;
    }

    double
    value(const dealii::Point<2> &x, const unsigned int component) const override
    {
      return at(x)[component];
    }

    const dealii::Tensor<2, 2> A;
    const dealii::Tensor<1, 2> b;
  };

  /// A field with all four gradient entries and a shift different, in metres.
  inline LinearField
  generic_linear_field()
  {
    dealii::Tensor<2, 2> A;
    A[0][0] = 2e-3;
    A[0][1] = -1e-3;
    A[1][0] = 5e-4;
    A[1][1] = 3e-3;
    dealii::Tensor<1, 2> b;
    b[0] = 1e-4;
    b[1] = -5e-5;
    return LinearField(A, b);
  }
} // namespace pdfe::fe::testing
