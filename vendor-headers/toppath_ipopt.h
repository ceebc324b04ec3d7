/*
 * toppath_ipopt.h -- declarations of the part of Ipopt's C interface that toppath uses.
 *
 * Written for the toppath project from the documented C ABI of Ipopt's IpStdCInterface.h
 * (Ipopt 3.11 and later): Number = double, Index = int, Int = int, Bool = int.
 * Only declarations of a stable C ABI are here; no Ipopt code. build.rs runs bindgen on this file.
 */
#ifndef TOPPATH_IPOPT_H
#define TOPPATH_IPOPT_H

#ifdef __cplusplus
extern "C" {
#endif

typedef double Number;
typedef int Index;
typedef int Int;
typedef int Bool;

/* Opaque problem handle. */
typedef struct IpoptProblemInfo *IpoptProblem;
typedef void *UserDataPtr;

/* Outcome of IpoptSolve (IpReturnCodes_inc.h). */
enum ApplicationReturnStatus {
  Solve_Succeeded = 0,
  Solved_To_Acceptable_Level = 1,
  Infeasible_Problem_Detected = 2,
  Search_Direction_Becomes_Too_Small = 3,
  Diverging_Iterates = 4,
  User_Requested_Stop = 5,
  Feasible_Point_Found = 6,
  Maximum_Iterations_Exceeded = -1,
  Restoration_Failed = -2,
  Error_In_Step_Computation = -3,
  Maximum_CpuTime_Exceeded = -4,
  Not_Enough_Degrees_Of_Freedom = -10,
  Invalid_Problem_Definition = -11,
  Invalid_Option = -12,
  Invalid_Number_Detected = -13,
  Unrecoverable_Exception = -100,
  NonIpopt_Exception_Thrown = -101,
  Insufficient_Memory = -102,
  Internal_Error = -199
};

/* Algorithm phase reported to the intermediate callback. */
enum AlgorithmMode { RegularMode = 0, RestorationPhaseMode = 1 };

typedef Bool (*Eval_F_CB)(Index n, Number *x, Bool new_x, Number *obj_value,
                          UserDataPtr user_data);
typedef Bool (*Eval_Grad_F_CB)(Index n, Number *x, Bool new_x, Number *grad_f,
                               UserDataPtr user_data);
typedef Bool (*Eval_G_CB)(Index n, Number *x, Bool new_x, Index m, Number *g,
                          UserDataPtr user_data);
typedef Bool (*Eval_Jac_G_CB)(Index n, Number *x, Bool new_x, Index m, Index nele_jac,
                              Index *iRow, Index *jCol, Number *values,
                              UserDataPtr user_data);
typedef Bool (*Eval_H_CB)(Index n, Number *x, Bool new_x, Number obj_factor, Index m,
                          Number *lambda, Bool new_lambda, Index nele_hess, Index *iRow,
                          Index *jCol, Number *values, UserDataPtr user_data);
typedef Bool (*Intermediate_CB)(Index alg_mod, Index iter_count, Number obj_value,
                                Number inf_pr, Number inf_du, Number mu, Number d_norm,
                                Number regularization_size, Number alpha_du,
                                Number alpha_pr, Index ls_trials, UserDataPtr user_data);

IpoptProblem CreateIpoptProblem(Index n, Number *x_L, Number *x_U, Index m, Number *g_L,
                                Number *g_U, Index nele_jac, Index nele_hess,
                                Index index_style, Eval_F_CB eval_f, Eval_G_CB eval_g,
                                Eval_Grad_F_CB eval_grad_f, Eval_Jac_G_CB eval_jac_g,
                                Eval_H_CB eval_h);
void FreeIpoptProblem(IpoptProblem ipopt_problem);
Bool AddIpoptStrOption(IpoptProblem ipopt_problem, char *keyword, char *val);
Bool AddIpoptNumOption(IpoptProblem ipopt_problem, char *keyword, Number val);
Bool AddIpoptIntOption(IpoptProblem ipopt_problem, char *keyword, Int val);
Bool OpenIpoptOutputFile(IpoptProblem ipopt_problem, char *file_name, Int print_level);
Bool SetIntermediateCallback(IpoptProblem ipopt_problem, Intermediate_CB intermediate_cb);
enum ApplicationReturnStatus IpoptSolve(IpoptProblem ipopt_problem, Number *x, Number *g,
                                        Number *obj_val, Number *mult_g, Number *mult_x_L,
                                        Number *mult_x_U, UserDataPtr user_data);

/* libipopt's loader of HSL solvers (HSLLoader.h of Ipopt 3.11; Fortran integers are int):
 * functions registered by LSL_setMA27 become Ipopt's MA27 for `linear_solver ma27`
 * (toppath registers its own sparse LDL^T factorisation there, src/solvers/ipopt/ma27.rs). */
typedef void (*ma27ad_t)(int *N, int *NZ, const int *IRN, const int *ICN, int *IW, int *LIW,
                         int *IKEEP, int *IW1, int *NSTEPS, int *IFLAG, int *ICNTL,
                         double *CNTL, int *INFO, double *OPS);
typedef void (*ma27bd_t)(int *N, int *NZ, const int *IRN, const int *ICN, double *A, int *LA,
                         int *IW, int *LIW, int *IKEEP, int *NSTEPS, int *MAXFRT, int *IW1,
                         int *ICNTL, double *CNTL, int *INFO);
typedef void (*ma27cd_t)(int *N, double *A, int *LA, int *IW, int *LIW, double *W, int *MAXFRT,
                         double *RHS, int *IW1, int *NSTEPS, int *ICNTL, double *CNTL);
typedef void (*ma27id_t)(int *ICNTL, double *CNTL);
void LSL_setMA27(ma27ad_t ma27ad, ma27bd_t ma27bd, ma27cd_t ma27cd, ma27id_t ma27id);

#ifdef __cplusplus
}
#endif

#endif /* TOPPATH_IPOPT_H */
