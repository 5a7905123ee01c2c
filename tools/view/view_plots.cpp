// vertebra-view generator: the plot series (exact samples, thinned by min/max
// per time bucket) and limit lines. Units are in every axis label.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "view_internal.h"

namespace vertebra::view::internal {
namespace {

// ------------------------------------------------------------ series thinning
// Keeps every sample when there are at most max_points; else, per time bucket,
// the smallest and the largest (in time order). NaN marks a gap (JSON null).
json Thin(const std::vector<double>& x, const std::vector<double>& y, int max_points) {
  json xs = json::array(), ys = json::array();
  const int n = static_cast<int>(x.size());
  auto emit = [&](int i) {
    xs.push_back(Step(x[i], 1e-6));
    if (std::isnan(y[i]))
      ys.push_back(nullptr);
    else
      ys.push_back(Sig(y[i]));
  };
  if (n <= max_points) {
    for (int i = 0; i < n; ++i) emit(i);
    return {{"x", xs}, {"y", ys}};
  }
  const int buckets = std::max(1, max_points / 2);
  const double per = static_cast<double>(n) / buckets;
  for (int b = 0; b < buckets; ++b) {
    const int lo = static_cast<int>(b * per), hi = std::min(n, static_cast<int>((b + 1) * per));
    int imin = -1, imax = -1;
    bool gap = false;
    for (int i = lo; i < hi; ++i) {
      if (std::isnan(y[i])) {
        gap = true;
        continue;
      }
      if (imin < 0 || y[i] < y[imin]) imin = i;
      if (imax < 0 || y[i] > y[imax]) imax = i;
    }
    if (imin < 0) {
      emit(lo);  // a bucket of gap only
      continue;
    }
    const int a = std::min(imin, imax), c = std::max(imin, imax);
    if (gap && std::isnan(y[lo])) emit(lo);
    emit(a);
    if (c != a) emit(c);
    if (gap && std::isnan(y[hi - 1])) emit(hi - 1);
  }
  if (xs.back().get<double>() < Step(x[n - 1], 1e-6)) emit(n - 1);
  return {{"x", xs}, {"y", ys}};
}

struct Plot {
  Plot(std::string id_, std::string group_, std::string title_, std::string y_label_)
      : id(std::move(id_)), group(std::move(group_)), title(std::move(title_)), y_label(std::move(y_label_)) {}
  std::string id, group, title, y_label;
  json series = json::array();
  json limits = json::array();  // {value, series (index) or color, label}
  std::string note;
};

json PlotJson(const Plot& p) {
  json j = {{"id", p.id}, {"group", p.group}, {"title", p.title}, {"yLabel", p.y_label},
            {"series", p.series}, {"limits", p.limits}};
  if (!p.note.empty()) j["note"] = p.note;
  return j;
}

void AddSeries(Plot* p, const std::string& name, const std::vector<double>& x,
               const std::vector<double>& y, int max_points, bool stepped = false) {
  json s = Thin(x, y, max_points);
  s["name"] = name;
  if (stepped) s["stepped"] = true;
  p->series.push_back(s);
}

void AddLimit(Plot* p, double value, int series, const std::string& label) {
  if (!std::isfinite(value)) return;
  p->limits.push_back({{"value", Sig(value)}, {"series", series}, {"label", label}});
}

}  // namespace

PlotsOut BuildPlots(const PlotInputs& in) {
  const Trajectory& traj = *in.trajectory;
  const RobotModel* model = in.model;
  const Terrain* terrain = in.terrain;
  const CsvTable* dense = in.dense;
  const JointTable& joints = *in.joints;
  const json& report = *in.report;
  const json& schedule = *in.schedule;
  const double T = traj.duration(), mu = in.mu;
  const int nt = model->num_torso_joints();
  TrajectorySample s;
  // Plot data from the plan at up to 1 kHz (at most 12 000 samples).
  const int max_pts = in.max_points;
  const int nplan = std::max(2, static_cast<int>(std::ceil(T * std::min(1000.0, 12000.0 / T))) + 1);
  std::vector<double> pt(nplan);
  std::vector<std::vector<double>> base(6, std::vector<double>(nplan)), torso(nt, std::vector<double>(nplan));
  std::vector<std::vector<double>> fn(kNumFeet, std::vector<double>(nplan)), margin_f(kNumFeet, std::vector<double>(nplan));
  for (int k = 0; k < nplan; ++k) {
    const double t = std::min(T, k * T / (nplan - 1));
    traj.Sample(t, &s);
    pt[k] = t;
    for (int i = 0; i < 3; ++i) base[i][k] = s.r[i], base[3 + i][k] = s.theta[i];
    for (int j = 0; j < nt && j < s.q.size(); ++j) torso[j][k] = s.q[j];
    for (int f = 0; f < kNumFeet; ++f) {
      if (!s.contact[f]) {
        fn[f][k] = NAN;
        margin_f[f][k] = NAN;
        continue;
      }
      const Vec3 n = terrain->Normal(s.p[f].x(), s.p[f].y());
      const double f_n = s.f[f].dot(n);
      fn[f][k] = f_n;
      margin_f[f][k] = mu * f_n - (s.f[f] - f_n * n).norm();
    }
  }
  std::vector<Plot> plots;
  {
    Plot p{"base_position", "base", "Base position r_IB (in I)", "position [m]"};
    for (int i = 0; i < 3; ++i) AddSeries(&p, std::string(1, "xyz"[i]), pt, base[i], max_pts);
    plots.push_back(p);
    Plot e{"base_euler", "base", "Base orientation (ZYX Euler angles)", "angle [rad]"};
    const char* names[3] = {"roll", "pitch", "yaw"};
    for (int i = 0; i < 3; ++i) AddSeries(&e, names[i], pt, base[3 + i], max_pts);
    plots.push_back(e);
  }
  {
    Plot p{"torso", "torso", "Torso joint positions", "angle [rad]"};
    if (nt == 0 || in.rigid) {
      p.note = "rigid plan: the torso is locked at its nominal posture";
    } else {
      for (int j = 0; j < nt; ++j) {
        AddSeries(&p, model->joint(j).name, pt, torso[j], max_pts);
        AddLimit(&p, model->joint(j).limits.lower, j, "lower");
        AddLimit(&p, model->joint(j).limits.upper, j, "upper");
      }
    }
    plots.push_back(p);
  }
  {
    Plot p{"normal_force", "forces", "Contact force along the terrain normal (stance)", "f·n [N]"};
    Plot m{"friction_margin", "forces", "Friction-cone margin μ f·n − |f_t| (≥ 0 inside the cone)", "margin [N]"};
    for (int f = 0; f < kNumFeet; ++f) {
      AddSeries(&p, FootName(f), pt, fn[f], max_pts);
      AddSeries(&m, FootName(f), pt, margin_f[f], max_pts);
    }
    AddLimit(&p, model->max_normal_force(), -1, "max normal force");
    AddLimit(&m, 0.0, -1, "cone boundary");
    char buf[64];
    std::snprintf(buf, sizeof buf, "μ = %.3g", mu);
    m.note = buf;
    plots.push_back(p);
    plots.push_back(m);
  }
  {
    Plot g{"gait", "forces", "Contact schedule (bar: stance)", "foot"};
    g.series = json::array();
    for (int f = 0; f < kNumFeet; ++f) {
      json xs = json::array(), ys = json::array();
      for (const auto& st : schedule[f]["stances"]) {
        xs.push_back(st[0]), ys.push_back(f), xs.push_back(st[1]), ys.push_back(f);
        xs.push_back(st[1]), ys.push_back(nullptr);
      }
      g.series.push_back({{"name", FootName(f)}, {"x", xs}, {"y", ys}});
    }
    plots.push_back(g);
  }
  for (int f = 0; f < kNumFeet; ++f) {
    const std::string foot = FootName(f);
    Plot pq{"q_" + foot, "legs", foot + " leg joint positions (dashed: limits)", "angle [rad]"};
    Plot pv{"qd_" + foot, "legs", foot + " leg joint rates (dashed: ±limit)", "rate [rad/s]"};
    Plot pt_{"tau_" + foot, "legs", foot + " leg joint torques, full-body inverse dynamics (dashed: ±effort)", "torque [N·m]"};
    const auto& js = model->leg(f).joints;
    for (std::size_t i = 0; i < js.size(); ++i) {
      const JointInfo& ji = model->joint(js[i]);
      const int si = static_cast<int>(i);
      AddSeries(&pq, ji.name, joints.t, joints.q[js[i]], max_pts);
      AddSeries(&pv, ji.name, joints.t, joints.qd[js[i]], max_pts);
      AddSeries(&pt_, ji.name, joints.t, joints.tau[js[i]], max_pts);
      if (!ji.continuous) {
        AddLimit(&pq, ji.limits.lower, si, "lower");
        AddLimit(&pq, ji.limits.upper, si, "upper");
      }
      AddLimit(&pv, ji.limits.velocity, si, "+limit");
      AddLimit(&pv, -ji.limits.velocity, si, "-limit");
      AddLimit(&pt_, ji.limits.effort, si, "+effort");
      AddLimit(&pt_, -ji.limits.effort, si, "-effort");
    }
    plots.push_back(pq);
    plots.push_back(pv);
    plots.push_back(pt_);
  }
  {
    Plot p{"dense", "dense", "Dense check: worst violation per family between constraint points (dashed: tolerance)",
           "violation [unit of each family]"};
    if (!dense) {
      p.note = "dense check not available (no dense.csv in the results folder)";
    } else {
      std::vector<double> t = *dense->Column("t");
      const json dj = report.contains("dense") && report["dense"].is_object() ? report["dense"] : json::object();
      int si = 0;
      for (int c = 0; c < dense->num_columns(); ++c) {
        const std::string& fam = dense->header[c];
        if (fam == "t") continue;
        std::string label = fam;
        const json fj = dj.contains(fam) && dj[fam].is_object() ? dj[fam] : json::object();
        if (fj.contains("unit") && fj["unit"].is_string()) label += " [" + fj["unit"].get<std::string>() + "]";
        AddSeries(&p, label, t, *dense->Column(fam), max_pts);
        if (fj.contains("tolerance") && fj["tolerance"].is_number())
          AddLimit(&p, fj["tolerance"].get<double>(), si, "tolerance");
        ++si;
      }
      if (si == 0) p.note = "dense.csv has no family columns";
    }
    plots.push_back(p);
  }

  PlotsOut out;
  for (const Plot& p : plots) {
    out.plots.push_back(PlotJson(p));
    out.series += static_cast<int>(p.series.size());
    out.charts += !p.series.empty();
  }
  return out;
}

}  // namespace vertebra::view::internal
