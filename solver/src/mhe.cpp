// Explicit instantiations: compiles the estimator and its EKF baseline with the control-path
// flags of tt::solver (no exceptions, no RTTI, EIGEN_NO_MALLOC) for float (target) and double.
#include "solver/ekf.hpp"
#include "solver/mhe.hpp"

namespace tt::solver {

template class Mhe<float, mhe::kHorizon>;
template class Mhe<double, mhe::kHorizon>;
template class TrailerEkf<float>;
template class TrailerEkf<double>;

// RAM budget of one float estimator (static object in the firmware).
static_assert(sizeof(Mhe<float, mhe::kHorizon>) <= std::size_t{48U} * 1024U, "MHE RAM budget");

}  // namespace tt::solver
