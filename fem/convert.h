/**
 * @file fem/convert.h
 * @brief The one place where deal.II's tensors meet the materials' Eigen types.
 */
#pragma once

#include <deal.II/base/point.h>
#include <deal.II/base/tensor.h>

#include <Eigen/Core>

namespace fem {

template <int dim>
Eigen::Matrix<double, dim, 1> to_eigen(const dealii::Tensor<1, dim>& t) {
  Eigen::Matrix<double, dim, 1> out;
  for (int d = 0; d < dim; ++d)
    out[d] = t[d];
  return out;
}

template <int dim>
dealii::Point<dim> to_point(const Eigen::Matrix<double, dim, 1>& x) {
  dealii::Point<dim> p;
  for (int d = 0; d < dim; ++d)
    p[d] = x[d];
  return p;
}

} // namespace fem
