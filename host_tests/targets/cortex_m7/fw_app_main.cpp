// Cortex-M7 firmware image (processor-in-the-loop): the whole firmware (tt::fw::App with the
// real NMHE + CeNMPC in float32, scheduler, supervisor, 100 Hz fixed-point loops, recorder)
// runs against a float model of eq. (1) for 40 s of simulated time. Linking it proves the
// no-heap guard on the whole firmware; the run reports per-task worst cases in SysTick ticks
// (under -icount shift=0 one tick = 40 instructions, deterministic) and fails if the vehicle
// does not engage, leaves the path, or any output is not finite.
#include <cmath>
#include <cstdint>

#include "board/cycle_clock.hpp"
#include "firmware/app.hpp"
#include "semihosting.hpp"
#include "stack_paint.hpp"

namespace sh = tt::board::semihost;

namespace {

tt::fw::App g_app;

struct Plant {  // eq. (1), no slip, beta held at 0 (as tools/fw_closed_loop --plant eq1)
  float xt = 0.0F, yt = 0.0F, th = 0.0F, xi = 0.0F, yi = 0.0F, ps = 0.0F;
  float dt = 0.0F, di = 0.0F, pedal = 0.0F, v = 0.0F;
  void step(float vt, float vi, float vp) {
    constexpr float kDeg = 0.017453292F;
    constexpr float h = 0.01F;
    dt += 20.0F * kDeg * vt * h;
    di += 10.0F * kDeg * vi * h;
    pedal += 2.0F * vp * h;
    pedal = pedal < 0.0F ? 0.0F : (pedal > 1.0F ? 1.0F : pedal);
    v += (2.0F * pedal - v) * h;
    const float T = std::tan(dt);
    xt += h * v * std::cos(th);
    yt += h * v * std::sin(th);
    th += h * v * T / 1.4F;
    xi += h * v * std::cos(ps);
    yi += h * v * std::sin(ps);
    ps += h * (v / 1.3F) * (std::sin(di) + (1.1F / 1.4F) * T * std::cos(di));
  }
};

float q1deg(float a) {
  constexpr float kDeg = 0.017453292F;
  return std::round(a / kDeg) * kDeg;
}

}  // namespace

extern "C" int tt_image_main() {
  tt::board::cycle_clock_init();
  const tt::perf::CycleClock clk = tt::board::cycle_clock();
  int failures = 0;
  tt::fw::AppConfig cfg = tt::fw::default_config();
  // The compact plant below is eq. (1), which does not tie the trailer to the hitch
  // (PAPER-NOTES 4): the estimator's articulation pseudo-measurement does not hold on it.
  cfg.mhe.sigma_hitch = 0.0F;
  if (g_app.init(cfg, clk) != tt::fw::InitStatus::kOk) {
    sh::write_line("init FAIL");
    return 1;
  }
  Plant p;
  {
    const auto a = g_app.path().at(3.0F);
    const auto b = g_app.path().at(0.6F);
    p.xt = a.x_m;
    p.yt = a.y_m;
    p.th = a.heading_rad;
    p.xi = b.x_m;
    p.yi = b.y_m;
    p.ps = b.heading_rad;
  }
  tt::fw::ActuatorOutputs out{};
  std::uint32_t seq = 0U;
  tt::fw::GnssSample fix{};
  bool engaged = false;
  float max_xte = 0.0F;
  constexpr std::uint32_t kTicks = 4000U;  // 40 s
  std::uint32_t startup_worst_frame = 0U;
  std::uint32_t startup_est_fb = 0U;
  for (std::uint32_t k = 0U; k < kTicks; ++k) {
    const std::uint64_t now = 1000000ULL + 10000ULL * k;
    if (k % 20U == 0U) {
      fix.t_us = now;
      fix.seq = ++seq;
      fix.quality = tt::fw::FixQuality::kRtkFixed;
      fix.tractor_valid = fix.trailer_valid = true;
      fix.x_t_m = p.xt;
      fix.y_t_m = p.yt;
      fix.x_i_m = p.xi;
      fix.y_i_m = p.yi;
    }
    tt::fw::SensorInputs in{};
    in.gnss = fix;
    in.steer = {now, true, true, true, q1deg(p.dt), q1deg(p.di), 0.0F};
    in.speed = {now, true, true, p.v, p.pedal};
    in.can.last_rx_us = now;
    in.op.engage = !engaged && g_app.telemetry().ready;
    g_app.tick(now, in, out);
    if (!engaged && g_app.mode() == tt::fw::Mode::kEngaged) {
      engaged = true;
      // Start-up transient (NMHE first-window initialisation, cold NMPC start) recorded apart.
      startup_worst_frame = g_app.scheduler().measured_worst_frame_ticks();
      startup_est_fb = g_app.task_stats(2U).exec.stats().max;
      g_app.reset_timing_stats();
    }
    float vt = out.steer_valve_t.to_float();
    float vi = out.steer_valve_i.to_float();
    float vp = out.throttle_valve.to_float();
    if (!out.autonomous) {  // operator drives straight at pedal 0.5 until engaged
      vt = -p.dt * 5.0F;
      vi = -p.di * 5.0F;
      vp = 4.0F * (0.5F - p.pedal);
    }
    if (!(std::isfinite(vt) && std::isfinite(vi) && std::isfinite(vp))) {
      ++failures;
    }
    p.step(vt, vi, vp);
    if (engaged && g_app.mode() == tt::fw::Mode::kEngaged) {
      const float e = std::fabs(g_app.telemetry().est_ctrl.ref.xte_tractor_m);
      max_xte = e > max_xte ? e : max_xte;
    }
  }
  sh::write("start-up (until engage): worst frame ticks ");
  sh::write_uint(startup_worst_frame);
  sh::write(" est_fb max_ticks ");
  sh::write_uint(startup_est_fb);
  sh::write_line("");
  sh::write_line("steady state (after engage):");
  for (std::size_t i = 0U; i < tt::fw::App::task_count(); ++i) {
    const auto& st = g_app.task_stats(i);
    sh::write("task ");
    sh::write(g_app.task_spec(i).name);
    sh::write(" runs ");
    sh::write_uint(st.exec.stats().count);
    sh::write(" max_ticks ");
    sh::write_uint(st.exec.stats().max);
    sh::write(" mean_ticks ");
    sh::write_uint(st.exec.stats().mean());
    sh::write(" budget_us ");
    sh::write_uint(g_app.task_spec(i).budget_us);
    sh::write_line("");
  }
  const auto& nt = g_app.builtin_nmpc().solver().timings();
  const auto& mt = g_app.builtin_mhe().solver().timings();
  sh::write("delay us n/min/mean/max ");
  sh::write_uint(g_app.telemetry().delay_us.count);
  sh::write(" ");
  sh::write_uint(g_app.telemetry().delay_us.min_or_zero());
  sh::write(" ");
  sh::write_uint(g_app.telemetry().delay_us.mean());
  sh::write(" ");
  sh::write_uint(g_app.telemetry().delay_us.max);
  sh::write_line("");
  sh::write("solver phases incl. start-up: nmpc prep/fb max_ticks ");
  sh::write_uint(nt.prep.stats().max);
  sh::write(" ");
  sh::write_uint(nt.fb.stats().max);
  sh::write(" mhe prep/fb max_ticks ");
  sh::write_uint(mt.prepare.stats().max);
  sh::write(" ");
  sh::write_uint(mt.feedback.stats().max);
  sh::write_line("");
  sh::write("worst frame ticks ");
  sh::write_uint(g_app.scheduler().measured_worst_frame_ticks());
  sh::write(" (1 tick = 40 instructions at -icount shift=0; frame = 10 ms)");
  sh::write_line("");
  sh::write("slips ");
  sh::write_uint(g_app.telemetry().slips_total);
  sh::write(" fallbacks ");
  sh::write_uint(g_app.telemetry().solver_fallbacks);
  sh::write(" max |xte| mm ");
  sh::write_uint(static_cast<std::uint64_t>(max_xte * 1000.0F));
  sh::write(" mode ");
  sh::write_line(tt::fw::to_string(g_app.mode()));
  sh::write("stack high-water ");
  sh::write_uint(tt::board::stack_high_water());
  sh::write_line(" bytes");
  if (!engaged) {
    sh::write_line("did not engage FAIL");
    ++failures;
  }
  if (!(max_xte < 0.2F)) {
    sh::write_line("left the path FAIL");
    ++failures;
  }
  sh::write_line(failures == 0 ? "m7 fw_app: PASS" : "m7 fw_app: FAILED");
  return failures == 0 ? 0 : 1;
}
