// Master-worker evaluation over MPI, as the paper's parallel MOGA (its Fig. 5): rank 0 runs the
// algorithm and the study database, ranks 1..n-1 evaluate designs. Built only when MPI is found
// and HULLOPT_WITH_MPI is on; then HULLOPT_OPT_HAVE_MPI is defined for users of this library.
#pragma once

#include <string>

#include "hullopt/optimizer/evaluator.hpp"

namespace hullopt::opt {

// Initializes MPI (thread level funneled) unless already initialized, finalizes it at the end
// if it initialized it.
class MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;
  int rank() const { return rank_; }
  int size() const { return size_; }
  // Rank 0 sends text (e.g. the run configuration) to every other rank; returns it on all ranks.
  std::string broadcast(const std::string& text) const;

 private:
  bool owns_ = false;
  int rank_ = 0, size_ = 1;
};

// On rank 0 of a session with at least two ranks. The destructor tells the workers to stop.
// With a timeout, a late evaluation is recorded as timed out and its result, when it comes, is
// dropped; the worker stays busy until then (MPI cannot interrupt it).
class MpiEvaluator final : public Evaluator {
 public:
  explicit MpiEvaluator(const MpiSession& session, double timeout_s = 0.0);
  ~MpiEvaluator() override;
  void run(const Problem& p, const std::vector<Vec>& xs, const DoneFn& done) override;
  int workers() const override { return size_ - 1; }

 private:
  int size_;
  double timeout_s_;
  std::vector<long> busy_;  // per rank: -1 free, else the sequence number it is working on
  long sequence_ = 0;
};

// On ranks 1..n-1: evaluates designs of p until rank 0's MpiEvaluator says stop.
void mpi_worker_loop(const Problem& p);

}  // namespace hullopt::opt
