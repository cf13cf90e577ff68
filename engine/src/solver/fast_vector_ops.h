// Faster kernels for the vector operations IDA spends most of its own time in, installed
// into the operation table of a serial N_Vector (SUNDIALS supports replacing any of
// them). Measured on Debian's SUNDIALS 6.4 build (docs/performance.md): its serial
// vector is compiled without optimization; its weighted RMS norm runs one long chain of
// dependent additions; without its fused operations a linear combination of k vectors
// (IDA's predictor, every step) is a scale and k − 1 linear sums, each reading and
// writing the result again.
//
// The elementwise operations (linear sums, scales, constants, linear combinations) wait:
// IDA issues them in runs (a step's predictor is two combinations of its history, a zero
// correction and two linear sums, before the residual reads any of them), and a run is
// carried out chunk by chunk, every operation over one chunk before the next, so that each
// vector is read from memory once per run rather than once per operation. A weighted norm
// runs the run and sums in the same pass; every other operation, and the vector's values
// handed out (N_VGetArrayPointer) or freed, runs it first. Per entry, the arithmetic and
// its order are the fallback's: the results are the same to the bit (the norms, in four
// partial sums per block of 8192 entries and the blocks' totals in order, instead of one
// chain, differ in the last bits) and deterministic, at every count of threads.
//
// A masked norm's mask (IDA's id vector, read by four norms a step) is held as a byte per
// entry from one norm to the next, while nothing here writes it and its values are not
// asked for: the masked norms read an eighth of it.
//
// A vector set to one constant (N_VConst: IDA's correction, zeroed at each step) is not
// written until an operation or a pointer needs its entries in memory; the operations
// that read it meanwhile take the constant for its entries.
//
// Whoever reads or writes a vector's values by a pointer held from before must call
// FlushVectorOps() after each IDA call first: the simulation does so in its checks of
// IDA's return flags, and IDA's callbacks ask for the values (N_VGetArrayPointer, which
// carries out what waits on the vectors before, and writes the one asked for). A mask
// is written only through a pointer asked for anew.
#ifndef KRON_ENGINE_SRC_SOLVER_FAST_VECTOR_OPS_H_
#define KRON_ENGINE_SRC_SOLVER_FAST_VECTOR_OPS_H_

#include <sundials/sundials_nvector.h>

namespace kron::solver {

/// A caller's elementwise kernel: z_i for i in [i0, i1), from x at any entries, by `data`.
using ChunkKernel = void (*)(const void* data, const double* x, sunindextype i0,
                             sunindextype i1, double* z);

/// Install the kernels into `v` (and so into every vector IDA clones from it).
void UseFastVectorOps(N_Vector v);

/// Carry out the operations this thread's vectors have waiting, and write the constants.
void FlushVectorOps();

/// Run this thread's vector operations on `threads` threads (1: this one alone), each
/// over its share of the entries of a run of 65 536 entries or more. Every result is the
/// same at every count, to the bit: a norm sums blocks of 8192 entries in a fixed order.
void SetVectorOpsThreads(int threads);

/// z ← kernel(x), waiting with the others and run chunk by chunk with them (IDA's error
/// weights, in the pass of the norm IDA asks for next). x must not be written until it
/// runs: an operation into x runs it first.
void EnqueueKernel(N_Vector x, N_Vector z, ChunkKernel kernel, const void* data);

/// The linear solver's answer left in b rather than in IDA's x: IDA's copy of x into b,
/// which follows (idaLsSolve, SUNDIALS 6.4), is then dropped, and x's writes are dropped
/// from here on (IDA zeroes x before each solve and reads it only for that copy).
void SolvedInPlace(N_Vector x, N_Vector b);

/// Takes z ← −z off the waiting operations when it is the last to write z and none after
/// it reads z, for the caller to apply (a linear solve of −b, as its answer negated).
bool TakeNegation(N_Vector z);

/// v's writes are dropped from here on, and those waiting that no waiting operation reads
/// after them: a vector whose values nothing reads (IDA's saved residual, read only by its
/// difference-quotient Jacobians, which kron does not use). An operation that reads such a
/// vector stops the process: its values would be stale. Forgotten when v is freed or its
/// values are asked for (N_VGetArrayPointer).
void DiscardWrites(N_Vector v);

}  // namespace kron::solver

#endif  // KRON_ENGINE_SRC_SOLVER_FAST_VECTOR_OPS_H_
