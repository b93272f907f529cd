#pragma once

#include <string>
#include <vector>

namespace vil::planner {

// A sparse nonlinear program with exact first and second derivatives, in
// plain C++ (no solver types), so the planners' formulations are testable on
// their own and the solver stays behind one function.
class NlpProblem {
 public:
  virtual ~NlpProblem() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void bounds(double* x_lower, double* x_upper, double* g_lower, double* g_upper) const = 0;
  virtual void starting_point(double* x) const = 0;
  // Warm start of the multipliers (bound z_L, z_U and constraint lambda); false: none.
  virtual bool starting_multipliers(double* /*z_lower*/, double* /*z_upper*/, double* /*lambda*/) const {
    return false;
  }
  // Scale factors Ipopt applies to variables and constraints (solved in
  // x * x_scale, g * g_scale), for formulations whose units differ by orders
  // of magnitude; false: Ipopt's own gradient-based scaling.
  virtual bool scaling(double* /*x_scale*/, double* /*g_scale*/) const { return false; }
  virtual double objective(const double* x) const = 0;
  virtual void objective_gradient(const double* x, double* grad) const = 0;
  virtual void constraints(const double* x, double* g) const = 0;
  // Triplet structure, fixed for the problem's lifetime; entries are unique.
  virtual void jacobian_structure(std::vector<int>& rows, std::vector<int>& cols) const = 0;
  virtual void jacobian_values(const double* x, double* values) const = 0;
  // Lower triangle (row >= col) of the Hessian of obj_factor*f + sum lambda_j g_j.
  virtual void hessian_structure(std::vector<int>& rows, std::vector<int>& cols) const = 0;
  virtual void hessian_values(const double* x, double obj_factor, const double* lambda, double* values) const = 0;
};

enum class NlpStatus { kSolved, kAcceptable, kInfeasible, kIterationLimit, kFailed };

struct NlpSettings {
  double tolerance = 1e-6;
  int max_iterations = 300;
  double mu_init = 0.1;  // smaller for a warm start close to the solution
  double max_cpu_time_s = 1.0;
  bool warm_start = false;  // use the problem's starting multipliers (warm_start_init_point)
};

struct NlpResult {
  NlpStatus status = NlpStatus::kFailed;
  std::string solver_status;  // Ipopt's own words
  int iterations = 0;
  double objective = 0.0;
  std::vector<double> x;
  std::vector<double> z_lower, z_upper, lambda;  // for warm-starting the next solve
  bool ok() const { return status == NlpStatus::kSolved || status == NlpStatus::kAcceptable; }
};

// Solves with Ipopt (exact Hessian, MUMPS). Ipopt allocates per solve: this
// runs in the 1 Hz planner, never in a control loop.
NlpResult solve_nlp(const NlpProblem& problem, const NlpSettings& settings);

const char* to_string(NlpStatus status);

}  // namespace vil::planner
