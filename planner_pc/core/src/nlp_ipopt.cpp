#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>

#include "vil/planner/nlp.hpp"

namespace vil::planner {

namespace {

using Ipopt::Index;
using Ipopt::Number;

class TnlpAdapter final : public Ipopt::TNLP {
 public:
  explicit TnlpAdapter(const NlpProblem& p)
      : p_(p),
        x_scale_(static_cast<std::size_t>(p.num_variables())),
        g_scale_(static_cast<std::size_t>(p.num_constraints())) {
    p_.jacobian_structure(jac_rows_, jac_cols_);
    p_.hessian_structure(hess_rows_, hess_cols_);
    scaled_ = p_.scaling(x_scale_.data(), g_scale_.data());
  }

  bool scaled() const { return scaled_; }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h, IndexStyleEnum& style) override {
    n = p_.num_variables();
    m = p_.num_constraints();
    nnz_jac = static_cast<Index>(jac_rows_.size());
    nnz_h = static_cast<Index>(hess_rows_.size());
    style = C_STYLE;
    return true;
  }
  bool get_bounds_info(Index, Number* xl, Number* xu, Index, Number* gl, Number* gu) override {
    p_.bounds(xl, xu, gl, gu);
    return true;
  }
  bool get_starting_point(Index, bool, Number* x, bool init_z, Number* z_l, Number* z_u, Index, bool init_lambda,
                          Number* lambda) override {
    p_.starting_point(x);
    if (init_z || init_lambda) {
      return p_.starting_multipliers(z_l, z_u, lambda);
    }
    return true;
  }
  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index, Number* x_scaling, bool& use_g_scaling,
                              Index, Number* g_scaling) override {
    obj_scaling = 1.0;
    use_x_scaling = use_g_scaling = scaled_;
    std::copy(x_scale_.begin(), x_scale_.end(), x_scaling);
    std::copy(g_scale_.begin(), g_scale_.end(), g_scaling);
    return true;
  }
  bool eval_f(Index, const Number* x, bool, Number& f) override {
    f = p_.objective(x);
    return true;
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    p_.objective_gradient(x, g);
    return true;
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    p_.constraints(x, g);
    return true;
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      std::copy(jac_rows_.begin(), jac_rows_.end(), rows);
      std::copy(jac_cols_.begin(), jac_cols_.end(), cols);
    } else {
      p_.jacobian_values(x, values);
    }
    return true;
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool, Index, Index* rows,
              Index* cols, Number* values) override {
    if (values == nullptr) {
      std::copy(hess_rows_.begin(), hess_rows_.end(), rows);
      std::copy(hess_cols_.begin(), hess_cols_.end(), cols);
    } else {
      p_.hessian_values(x, obj_factor, lambda, values);
    }
    return true;
  }
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l, const Number* z_u, Index m,
                         const Number*, const Number* lambda, Number obj, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    x_.assign(x, x + n);
    z_l_.assign(z_l, z_l + n);
    z_u_.assign(z_u, z_u + n);
    lambda_.assign(lambda, lambda + m);
    objective_ = obj;
  }

  std::vector<double> x_, z_l_, z_u_, lambda_;
  double objective_ = 0.0;

 private:
  const NlpProblem& p_;
  std::vector<double> x_scale_, g_scale_;
  bool scaled_ = false;
  std::vector<int> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
};

NlpStatus classify(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return NlpStatus::kSolved;
    case Ipopt::Solved_To_Acceptable_Level: return NlpStatus::kAcceptable;
    case Ipopt::Infeasible_Problem_Detected: return NlpStatus::kInfeasible;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded: return NlpStatus::kIterationLimit;
    default: return NlpStatus::kFailed;
  }
}

const char* ipopt_words(Ipopt::ApplicationReturnStatus s) {
  switch (s) {
    case Ipopt::Solve_Succeeded: return "Solve_Succeeded";
    case Ipopt::Solved_To_Acceptable_Level: return "Solved_To_Acceptable_Level";
    case Ipopt::Infeasible_Problem_Detected: return "Infeasible_Problem_Detected";
    case Ipopt::Search_Direction_Becomes_Too_Small: return "Search_Direction_Becomes_Too_Small";
    case Ipopt::Diverging_Iterates: return "Diverging_Iterates";
    case Ipopt::User_Requested_Stop: return "User_Requested_Stop";
    case Ipopt::Feasible_Point_Found: return "Feasible_Point_Found";
    case Ipopt::Maximum_Iterations_Exceeded: return "Maximum_Iterations_Exceeded";
    case Ipopt::Restoration_Failed: return "Restoration_Failed";
    case Ipopt::Error_In_Step_Computation: return "Error_In_Step_Computation";
    case Ipopt::Maximum_CpuTime_Exceeded: return "Maximum_CpuTime_Exceeded";
    case Ipopt::Not_Enough_Degrees_Of_Freedom: return "Not_Enough_Degrees_Of_Freedom";
    case Ipopt::Invalid_Problem_Definition: return "Invalid_Problem_Definition";
    case Ipopt::Invalid_Option: return "Invalid_Option";
    case Ipopt::Invalid_Number_Detected: return "Invalid_Number_Detected";
    default: return "Ipopt_Internal_Error";
  }
}

}  // namespace

NlpResult solve_nlp(const NlpProblem& problem, const NlpSettings& settings) {
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", 0);
  app->Options()->SetStringValue("sb", "yes");
  app->Options()->SetNumericValue("tol", settings.tolerance);
  app->Options()->SetIntegerValue("max_iter", settings.max_iterations);
  app->Options()->SetNumericValue("mu_init", settings.mu_init);
  app->Options()->SetNumericValue("max_cpu_time", settings.max_cpu_time_s);
  app->Options()->SetStringValue("hessian_approximation", "exact");
  // Measured on the planners' problems (bench_planner): the adaptive barrier
  // update needs about a third fewer iterations than the monotone default.
  // On these small KKT systems MUMPS' per-call overhead dominates: its default
  // 1000 % workspace reserve, its own row scaling (the problems scale
  // themselves) and the automatic choice of ordering cost time, and plain AMD
  // orders them as well. Ipopt's residual check after each step solve
  // (fast_step_computation) cost about 15 % of an iteration without changing
  // any iteration count.
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  app->Options()->SetIntegerValue("mumps_mem_percent", 10);
  app->Options()->SetIntegerValue("mumps_pivot_order", 0);
  app->Options()->SetIntegerValue("mumps_scaling", 0);
  app->Options()->SetStringValue("fast_step_computation", "yes");
  if (settings.warm_start) {
    app->Options()->SetStringValue("warm_start_init_point", "yes");
    app->Options()->SetNumericValue("warm_start_bound_push", 1e-6);
    app->Options()->SetNumericValue("warm_start_mult_bound_push", 1e-6);
    app->Options()->SetStringValue("mu_strategy", "monotone");
  }
  Ipopt::SmartPtr<TnlpAdapter> tnlp = new TnlpAdapter(problem);
  if (tnlp->scaled()) {
    app->Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  }
  NlpResult result;
  if (app->Initialize() != Ipopt::Solve_Succeeded) {
    result.solver_status = "Ipopt initialization failed";
    return result;
  }
  const auto status = app->OptimizeTNLP(Ipopt::SmartPtr<Ipopt::TNLP>(Ipopt::GetRawPtr(tnlp)));
  result.status = classify(status);
  result.solver_status = ipopt_words(status);
  result.x = tnlp->x_;
  result.z_lower = tnlp->z_l_;
  result.z_upper = tnlp->z_u_;
  result.lambda = tnlp->lambda_;
  result.objective = tnlp->objective_;
  if (Ipopt::IsValid(app->Statistics())) {
    result.iterations = app->Statistics()->IterationCount();
  }
  return result;
}

const char* to_string(NlpStatus status) {
  switch (status) {
    case NlpStatus::kSolved: return "solved";
    case NlpStatus::kAcceptable: return "acceptable";
    case NlpStatus::kInfeasible: return "infeasible";
    case NlpStatus::kIterationLimit: return "iteration limit";
    case NlpStatus::kFailed: return "failed";
  }
  return "?";
}

}  // namespace vil::planner
