// Whole-plan conversion to joint space (plan_to_joints.h): output and
// collocation times, the chunked multi-threaded loop over samples and the
// statistics merged in chunk order.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <thread>

#include "output_rate.h"
#include "plan_statistics.h"
#include "vertebra/common/finite_json.h"
#include "vertebra/common/limits.h"
#include "vertebra/ik/plan_to_joints.h"

namespace vertebra {

using internal::AccuracyStats;
using internal::SampleStats;
using internal::Summary;

std::vector<double> OutputSampleTimes(double T, double rate) {
  std::vector<double> t;
  const double period = 1.0 / rate;
  for (long k = 0;; ++k) {
    const double tk = static_cast<double>(k) / rate;
    if (tk >= T - 1e-6 * period) break;
    t.push_back(tk);
  }
  t.push_back(T);
  return t;
}

std::vector<double> CollocationTimes(double T, double dt) { return UniformSampleTimes(dt, T); }

namespace {

constexpr double kTimeMatch = 1e-9;  // [s] a sample is at a collocation time

JointTrajectory MakeJointTrajectory(const RobotModel& model, int N) {
  JointTrajectory jt;
  const int nj = model.num_joints();
  jt.joint_names = model.joint_names();
  jt.leg_joint_feet.assign(nj, -1);
  for (int f = 0; f < kNumFeet; ++f)
    for (int idx : model.leg(f).joints) jt.leg_joint_feet[idx] = f;
  jt.t.resize(N);
  jt.q.resize(nj, N);
  jt.qd.resize(nj, N);
  jt.qdd.resize(nj, N);
  jt.tau.resize(nj, N);
  jt.tau_qs.resize(nj, N);
  jt.q_needed.resize(nj, N);
  jt.contact.resize(N);
  return jt;
}

void Store(const JointSample& js, int k, JointTrajectory* jt) {
  jt->t[k] = js.t;
  jt->q.col(k) = js.q;
  jt->qd.col(k) = js.qd;
  jt->qdd.col(k) = js.qdd;
  jt->tau.col(k) = js.tau;
  jt->tau_qs.col(k) = js.tau_qs;
  jt->q_needed.col(k) = js.q_needed;
  jt->contact[k] = js.contact;
}

bool NearAny(double t, const std::vector<double>& times) {
  auto it = std::lower_bound(times.begin(), times.end(), t - kTimeMatch);
  return it != times.end() && std::abs(*it - t) <= kTimeMatch;
}


void AccumulateAccuracy(JointTrajectoryConverter* conv, const TrajectorySample& s,
                        const JointSample& js, AccuracyStats* acc) {
  const Vec6 plan = JointTrajectoryConverter::PlanBaseAcceleration(s);
  const Vec6 cd = conv->CdBaseAcceleration(s, js);
  const Vec6 trbd = conv->TrbdBaseAcceleration(s);
  acc->cd_vs_plan.Add(s.t, cd, plan);
  acc->cd_vs_trbd.Add(s.t, cd, trbd);
  acc->trbd_vs_plan.Add(s.t, trbd, plan);
}

// Samples are converted in fixed chunks of kChunkSamples, each with its own
// statistics, merged in chunk order: the result does not depend on the number
// of threads.
constexpr int kChunkSamples = 256;

// What the conversion loop does with the model-accuracy check at a sample that
// lies on a collocation time.
enum class AtCollocation {
  kSkip,        // done separately at the exact collocation times (plan input)
  kAccumulate,  // counted as a collocation-point sample (trajectory.csv input)
};

struct ChunkResult {
  explicit ChunkResult(int max_listed) : st(max_listed) {}
  SampleStats st;
  AccuracyStats at, between;
  Status status;
};

int NumThreads(const PlanToJointsOptions& o, int num_chunks) {
  int n = o.threads > 0 ? o.threads : static_cast<int>(std::thread::hardware_concurrency());
  return std::clamp(n, 1, std::max(num_chunks, 1));
}

// Converts samples 0..N-1, sample k given by sample_at(k, &s) (thread-safe),
// into jt (sized for N), with the statistics merged into st / at / between.
template <typename SampleAt>
Status ConvertSamples(const RobotModelPtr& model, const PlanToJointsOptions& options, int N,
                      const std::vector<double>& colloc, AtCollocation at_colloc,
                      const SampleAt& sample_at, JointTrajectory* jt, SampleStats* st,
                      AccuracyStats* at, AccuracyStats* between) {
  const int num_chunks = (N + kChunkSamples - 1) / kChunkSamples;
  std::vector<ChunkResult> chunks(num_chunks, ChunkResult(options.max_listed_times));
  std::atomic<int> next_chunk{0};
  auto work = [&](JointTrajectoryConverter* conv) {
    TrajectorySample s;
    JointSample js = conv->MakeSample();
    for (int c = next_chunk++; c < num_chunks; c = next_chunk++) {
      ChunkResult& r = chunks[c];
      const int end = std::min(N, (c + 1) * kChunkSamples);
      for (int k = c * kChunkSamples; k < end; ++k) {
        sample_at(k, &s);
        if (Status st_k = conv->Calc(s, &js); !st_k.ok()) {
          r.status = st_k.WithContext("t = " + std::to_string(s.t));
          break;
        }
        Store(js, k, jt);
        r.st.Add(js, options.singular_sigma_min, options.singular_condition);
        if (!options.model_accuracy) continue;
        if (!NearAny(s.t, colloc)) {
          AccumulateAccuracy(conv, s, js, &r.between);
        } else if (at_colloc == AtCollocation::kAccumulate) {
          AccumulateAccuracy(conv, s, js, &r.at);
        }
      }
    }
  };
  const int num_threads = NumThreads(options, num_chunks);
  std::vector<JointTrajectoryConverter> convs;
  convs.reserve(num_threads);
  for (int i = 0; i < num_threads; ++i) {
    Result<JointTrajectoryConverter> conv = JointTrajectoryConverter::Create(model, options);
    if (!conv.ok()) return conv.status();
    convs.push_back(std::move(*conv));
  }
  {
    std::vector<std::thread> threads;
    for (int i = 1; i < num_threads; ++i) threads.emplace_back(work, &convs[i]);
    work(&convs[0]);
    for (std::thread& t : threads) t.join();
  }
  for (const ChunkResult& r : chunks) {  // the earliest failing sample's error
    if (!r.status.ok()) return r.status;
    st->Merge(r.st);
    at->Merge(r.at);
    between->Merge(r.between);
  }
  return Status::Ok();
}

}  // namespace

namespace internal {

Status CheckRate(double rate_hz, double span) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz) || rate_hz > limits::kMaxIkRate)
    return InvalidArgument("rate: must be a finite number in (0, " + ShortestDecimal(limits::kMaxIkRate) +
                           "] Hz, got " + ShortestDecimal(rate_hz));
  const double samples = std::ceil(span * rate_hz - 1e-6) + 1.0;  // as OutputSampleTimes
  if (!(samples <= limits::kMaxSamples))
    return InvalidArgument("rate: " + ShortestDecimal(rate_hz) + " Hz over " + ShortestDecimal(span) + " s gives " +
                           ShortestDecimal(samples) + " samples, at most " + ShortestDecimal(limits::kMaxSamples) +
                           " allowed");
  return Status::Ok();
}

}  // namespace internal

Result<JointTrajectory> PlanToJoints(const RobotModelPtr& model, const SampledMotion& trajectory,
                                     const PlanToJointsOptions& options) {
  VERTEBRA_RETURN_IF_ERROR(internal::CheckRate(options.rate_hz, trajectory.duration()));
  Result<JointTrajectoryConverter> conv = JointTrajectoryConverter::Create(model, options);
  if (!conv.ok()) return conv.status();
  const int nt = trajectory.num_torso_joints();
  if (nt != 0 && nt != model->num_torso_joints())
    return FailedPrecondition("plan has " + std::to_string(nt) + " torso joints; robot '" +
                              model->id() + "' has " + std::to_string(model->num_torso_joints()));
  const double T = trajectory.duration();
  const std::vector<double> times = OutputSampleTimes(T, options.rate_hz);
  const std::vector<double> colloc = CollocationTimes(T, options.collocation_dt);
  const int N = static_cast<int>(times.size());
  JointTrajectory jt = MakeJointTrajectory(*model, N);
  SampleStats st(options.max_listed_times);
  AccuracyStats at, between;
  auto sample_at = [&](int k, TrajectorySample* s) {
    trajectory.Sample(times[k], s);
    s->t = times[k];
  };
  VERTEBRA_RETURN_IF_ERROR(ConvertSamples(model, options, N, colloc, AtCollocation::kSkip,
                                          sample_at, &jt, &st, &at, &between));
  if (options.model_accuracy) {
    TrajectorySample s;
    JointSample js = conv->MakeSample();
    for (double t : colloc) {
      trajectory.Sample(t, &s);
      s.t = t;
      VERTEBRA_RETURN_IF_ERROR(conv->Calc(s, &js));
      AccumulateAccuracy(&*conv, s, js, &at);
    }
  }
  jt.summary = Summary(*model, options, jt, st, options.model_accuracy ? &at : nullptr, &between);
  jt.summary["rate_hz"] = options.rate_hz;
  jt.summary["duration"] = T;
  return jt;
}

Result<JointTrajectory> SamplesToJoints(const RobotModelPtr& model,
                                        const std::vector<TrajectorySample>& samples,
                                        const PlanToJointsOptions& options) {
  Result<JointTrajectoryConverter> conv = JointTrajectoryConverter::Create(model, options);
  if (!conv.ok()) return conv.status();
  if (samples.empty()) return InvalidArgument("samples: empty");
  const double T = samples.back().t;
  const std::vector<double> colloc = CollocationTimes(T, options.collocation_dt);
  const int N = static_cast<int>(samples.size());
  JointTrajectory jt = MakeJointTrajectory(*model, N);
  SampleStats st(options.max_listed_times);
  AccuracyStats at, between;
  auto sample_at = [&](int k, TrajectorySample* s) { *s = samples[k]; };
  VERTEBRA_RETURN_IF_ERROR(ConvertSamples(model, options, N, colloc, AtCollocation::kAccumulate,
                                          sample_at, &jt, &st, &at, &between));
  jt.summary = Summary(*model, options, jt, st, options.model_accuracy ? &at : nullptr, &between);
  jt.summary["duration"] = T;
  return jt;
}


}  // namespace vertebra
