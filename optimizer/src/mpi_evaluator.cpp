#include "hullopt/optimizer/mpi_evaluator.hpp"

#include <mpi.h>

#include <chrono>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

namespace hullopt::opt {
namespace {

constexpr int kTagDesign = 1;  // master -> worker: [sequence, x...] as doubles
constexpr int kTagStop = 2;    // master -> worker: no payload
constexpr int kTagResult = 3;  // worker -> master: packed Evaluation

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) throw std::runtime_error(std::string("MPI: ") + what + " failed");
}

// A result travels as two messages: numbers [seq, status, nf, ng, nh, wall, started, finished,
// f..., g..., h...] and then the text "error\0artifact" (same source, so they stay in order).
constexpr int kTagText = 4;

Vec pack_numbers(long seq, const Evaluation& e) {
  Vec v = {static_cast<double>(seq),
           static_cast<double>(static_cast<int>(e.status)),
           static_cast<double>(e.out.f.size()),
           static_cast<double>(e.out.g.size()),
           static_cast<double>(e.out.h.size()),
           e.wall_s,
           e.started,
           e.finished};
  for (const Vec* part : {&e.out.f, &e.out.g, &e.out.h})
    v.insert(v.end(), part->begin(), part->end());
  return v;
}

Evaluation unpack(const Vec& v, const std::string& text, long& seq) {
  if (v.size() < 8) throw std::runtime_error("MPI: truncated result message");
  Evaluation e;
  seq = static_cast<long>(v[0]);
  e.status = static_cast<EvalStatus>(static_cast<int>(v[1]));
  const auto nf = static_cast<std::size_t>(v[2]), ng = static_cast<std::size_t>(v[3]),
             nh = static_cast<std::size_t>(v[4]);
  if (v.size() != 8 + nf + ng + nh) throw std::runtime_error("MPI: malformed result message");
  e.wall_s = v[5];
  e.started = v[6];
  e.finished = v[7];
  auto it = v.begin() + 8;
  e.out.f.assign(it, it + static_cast<long>(nf));
  it += static_cast<long>(nf);
  e.out.g.assign(it, it + static_cast<long>(ng));
  it += static_cast<long>(ng);
  e.out.h.assign(it, it + static_cast<long>(nh));
  const auto cut = text.find('\0');
  e.error = text.substr(0, cut);
  if (cut != std::string::npos) e.out.artifact = text.substr(cut + 1);
  return e;
}

}  // namespace

MpiSession::MpiSession() {
  int ready = 0;
  MPI_Initialized(&ready);
  if (!ready) {
    int provided = 0;
    check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    owns_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
  if (owns_) MPI_Finalize();
}

std::string MpiSession::broadcast(const std::string& text) const {
  long n = rank_ == 0 ? static_cast<long>(text.size()) : 0;
  check(MPI_Bcast(&n, 1, MPI_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  std::string s = rank_ == 0 ? text : std::string(static_cast<std::size_t>(n), '\0');
  if (n > 0)
    check(MPI_Bcast(s.data(), static_cast<int>(n), MPI_CHAR, 0, MPI_COMM_WORLD), "MPI_Bcast");
  return s;
}

MpiEvaluator::MpiEvaluator(const MpiSession& session, double timeout_s)
    : size_(session.size()),
      timeout_s_(timeout_s),
      busy_(static_cast<std::size_t>(session.size()), -1) {
  if (session.rank() != 0) throw std::logic_error("MpiEvaluator lives on rank 0");
  if (size_ < 2)
    throw std::invalid_argument("MPI evaluation needs at least 2 ranks (mpirun -np 3 ...)");
}

MpiEvaluator::~MpiEvaluator() {
  for (int r = 1; r < size_; ++r) MPI_Send(nullptr, 0, MPI_DOUBLE, r, kTagStop, MPI_COMM_WORLD);
}

void MpiEvaluator::run(const Problem& p, const std::vector<Vec>& xs, const DoneFn& done) {
  using Clock = std::chrono::steady_clock;
  struct Pending {
    std::size_t index;
    int rank;
    Clock::time_point deadline;
    double started;
  };
  std::map<long, Pending> pending;  // by sequence number
  std::size_t next = 0;
  (void)p;
  while (next < xs.size() || !pending.empty()) {
    for (int r = 1; r < size_ && next < xs.size(); ++r) {
      if (busy_[static_cast<std::size_t>(r)] >= 0) continue;
      const long seq = sequence_++;
      Vec msg;
      msg.push_back(static_cast<double>(seq));
      msg.insert(msg.end(), xs[next].begin(), xs[next].end());
      check(MPI_Send(msg.data(), static_cast<int>(msg.size()), MPI_DOUBLE, r, kTagDesign,
                     MPI_COMM_WORLD),
            "MPI_Send");
      busy_[static_cast<std::size_t>(r)] = seq;
      const auto timeout = std::chrono::duration_cast<Clock::duration>(
          std::chrono::duration<double>(timeout_s_ > 0 ? timeout_s_ : 1e9));
      pending[seq] = {next, r, Clock::now() + timeout, unix_now()};
      ++next;
    }
    int flag = 0;
    MPI_Status st;
    check(MPI_Iprobe(MPI_ANY_SOURCE, kTagResult, MPI_COMM_WORLD, &flag, &st), "MPI_Iprobe");
    if (flag) {
      int n = 0;
      MPI_Get_count(&st, MPI_DOUBLE, &n);
      Vec nums(static_cast<std::size_t>(n));
      check(MPI_Recv(nums.data(), n, MPI_DOUBLE, st.MPI_SOURCE, kTagResult, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "MPI_Recv");
      MPI_Status st_text;
      check(MPI_Probe(st.MPI_SOURCE, kTagText, MPI_COMM_WORLD, &st_text), "MPI_Probe");
      int chars = 0;
      MPI_Get_count(&st_text, MPI_CHAR, &chars);
      std::string text(static_cast<std::size_t>(chars), '\0');
      check(MPI_Recv(text.data(), chars, MPI_CHAR, st.MPI_SOURCE, kTagText, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE),
            "MPI_Recv");
      long seq = 0;
      Evaluation e = unpack(nums, text, seq);
      busy_[static_cast<std::size_t>(st.MPI_SOURCE)] = -1;
      auto it = pending.find(seq);
      if (it == pending.end()) continue;  // a result that came after its timeout
      e.x = xs[it->second.index];
      e.worker = st.MPI_SOURCE;
      const std::size_t index = it->second.index;
      pending.erase(it);
      done(index, std::move(e));
      continue;
    }
    const auto now = Clock::now();
    for (auto it = pending.begin(); it != pending.end();) {
      if (now < it->second.deadline) {
        ++it;
        continue;
      }
      Evaluation e;
      e.x = xs[it->second.index];
      e.status = EvalStatus::timeout;
      e.error = "timed out after " + std::to_string(timeout_s_) + " s on MPI rank " +
                std::to_string(it->second.rank);
      e.worker = it->second.rank;
      e.started = it->second.started;
      e.finished = unix_now();
      e.wall_s = e.finished - e.started;
      const std::size_t index = it->second.index;
      it = pending.erase(it);
      done(index, std::move(e));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void mpi_worker_loop(const Problem& p) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  for (;;) {
    MPI_Status st;
    check(MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st), "MPI_Probe");
    int n = 0;
    MPI_Get_count(&st, MPI_DOUBLE, &n);
    Vec msg(static_cast<std::size_t>(n));
    check(MPI_Recv(msg.data(), n, MPI_DOUBLE, 0, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    if (st.MPI_TAG == kTagStop) return;
    if (msg.empty()) continue;
    const long seq = static_cast<long>(msg[0]);
    EvalContext ctx;
    ctx.worker = rank;
    ctx.eval_id = seq;
    const Evaluation e = evaluate_once(p, std::span<const double>(msg).subspan(1), ctx);
    Vec nums = pack_numbers(seq, e);
    std::string text = e.error;
    text.push_back('\0');
    text += e.out.artifact;
    check(MPI_Send(nums.data(), static_cast<int>(nums.size()), MPI_DOUBLE, 0, kTagResult,
                   MPI_COMM_WORLD),
          "MPI_Send");
    check(
        MPI_Send(text.data(), static_cast<int>(text.size()), MPI_CHAR, 0, kTagText, MPI_COMM_WORLD),
        "MPI_Send");
  }
}

}  // namespace hullopt::opt
