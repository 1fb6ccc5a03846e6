// Exact discretisation of small linear time-invariant systems driven by white noise.
// Everything here uses +, -, *, / on fixed-size Eigen matrices only (no libm calls), so the
// discrete coefficients, like the random stream, are identical on every platform.
#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>

namespace snaphover::lti {

// Matrix exponential by scaling and squaring with a degree-20 Taylor polynomial: A is scaled
// by 2^-s until its infinity norm is at most 1/2 (exact, powers of two), where the truncation
// error is below 0.5^21/21! ~ 1e-25, and the result is squared s times.
template <typename Matrix>
Matrix expm(const Matrix& a) {
  const double norm = a.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  if (norm > 0.5) {
    std::frexp(norm / 0.5, &squarings);  // 2^(squarings-1) <= norm/0.5 < 2^squarings
  }
  const Matrix scaled = a * std::ldexp(1.0, -squarings);
  const Matrix identity = Matrix::Identity(a.rows(), a.cols());
  Matrix result = identity;
  for (int k = 20; k >= 1; --k) result = identity + scaled * result / static_cast<double>(k);
  for (int i = 0; i < squarings; ++i) result = result * result;
  return result;
}

// x' = A x + B w with white noise w of intensity q (E[w(t) w(s)] = q delta(t - s)), sampled
// every dt: x[k+1] = phi x[k] + n[k] with n[k] ~ N(0, qd) exactly (no Euler approximation).
template <int N>
struct DiscreteNoiseModel {
  Eigen::Matrix<double, N, N> phi;  // e^{A dt}
  Eigen::Matrix<double, N, N> qd;   // integral_0^dt e^{A t} B q B^T e^{A^T t} dt
};

// Stationary covariance P of x' = A x + B w (A Hurwitz): A P + P A^T + B q B^T = 0, solved as
// the N^2 x N^2 linear system (I kron A + A kron I) vec P = -vec(B q B^T).
template <int N>
Eigen::Matrix<double, N, N> stationary_covariance(const Eigen::Matrix<double, N, N>& a,
                                                  const Eigen::Matrix<double, N, 1>& b,
                                                  double q) {
  Eigen::Matrix<double, N * N, N * N> k = Eigen::Matrix<double, N * N, N * N>::Zero();
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j < N; ++j) {
      // (A P + P A^T)_{ij} = sum_l A_il P_lj + P_il A_jl; vec index (column-major) of P_rc is r + N c.
      for (int l = 0; l < N; ++l) {
        k(i + N * j, l + N * j) += a(i, l);
        k(i + N * j, i + N * l) += a(j, l);
      }
    }
  }
  const Eigen::Matrix<double, N, N> source = b * q * b.transpose();
  Eigen::Matrix<double, N * N, 1> rhs;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) rhs(i + N * j) = -source(i, j);
  const Eigen::Matrix<double, N * N, 1> vec_p = k.fullPivLu().solve(rhs);
  Eigen::Matrix<double, N, N> p;
  for (int j = 0; j < N; ++j)
    for (int i = 0; i < N; ++i) p(i, j) = vec_p(i + N * j);
  return 0.5 * (p + p.transpose());
}

// Van Loan (1978): exp([[-A, B q B^T], [0, A^T]] dt) = [[., phi^-1 qd], [0, phi^T]]. Accurate
// while ||A dt|| is moderate; its e^{-A dt} block grows without bound for long steps.
template <int N>
DiscreteNoiseModel<N> discretize_van_loan(const Eigen::Matrix<double, N, N>& a,
                                          const Eigen::Matrix<double, N, 1>& b, double q,
                                          double dt) {
  Eigen::Matrix<double, 2 * N, 2 * N> m = Eigen::Matrix<double, 2 * N, 2 * N>::Zero();
  m.template topLeftCorner<N, N>() = -a * dt;
  m.template topRightCorner<N, N>() = b * q * b.transpose() * dt;
  m.template bottomRightCorner<N, N>() = a.transpose() * dt;
  const Eigen::Matrix<double, 2 * N, 2 * N> e = expm(m);
  DiscreteNoiseModel<N> out;
  out.phi = e.template bottomRightCorner<N, N>().transpose();
  out.qd = out.phi * e.template topRightCorner<N, N>();
  out.qd = 0.5 * (out.qd + out.qd.transpose()).eval();  // exact symmetry for the Cholesky factor
  return out;
}

// The exact discretisation for any step of a stable (Hurwitz) A: Van Loan for steps up to
// ||A dt|| = 1; beyond, phi = e^{A dt} alone (which only decays) and the equally exact
// qd = P - phi P phi^T from the stationary covariance P, which has no cancellation there.
template <int N>
DiscreteNoiseModel<N> discretize(const Eigen::Matrix<double, N, N>& a,
                                 const Eigen::Matrix<double, N, 1>& b, double q, double dt) {
  const double norm = (a * dt).cwiseAbs().rowwise().sum().maxCoeff();
  if (norm <= 1.0) return discretize_van_loan<N>(a, b, q, dt);
  DiscreteNoiseModel<N> out;
  out.phi = expm(Eigen::Matrix<double, N, N>(a * dt));
  const Eigen::Matrix<double, N, N> p = stationary_covariance<N>(a, b, q);
  out.qd = p - out.phi * p * out.phi.transpose();
  out.qd = 0.5 * (out.qd + out.qd.transpose()).eval();
  return out;
}

// Lower Cholesky factor of a symmetric positive semi-definite matrix (LDL^T with pivoting so a
// zero-variance direction, e.g. W20 = 0, is allowed): returns G with G G^T = s.
template <int N>
Eigen::Matrix<double, N, N> noise_factor(const Eigen::Matrix<double, N, N>& s) {
  Eigen::LDLT<Eigen::Matrix<double, N, N>> ldlt(s);
  Eigen::Matrix<double, N, 1> d = ldlt.vectorD();
  for (int i = 0; i < N; ++i) d(i) = d(i) > 0.0 ? std::sqrt(d(i)) : 0.0;
  Eigen::Matrix<double, N, N> l = ldlt.matrixL();
  Eigen::Matrix<double, N, N> g = ldlt.transpositionsP().transpose() * (l * d.asDiagonal());
  return g;
}

}  // namespace snaphover::lti
