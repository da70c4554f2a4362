// omni-bench: the test bench for three-omni-wheel robots. Parses the command line, builds the
// configuration, runs the chosen experiment and prints its result.

#include <cmath>
#include <cstdio>
#include <iostream>
#include <numbers>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "omni/bench/kinematics_check.hpp"
#include "omni/core/kinematics.hpp"

namespace {

constexpr int kExitBadUsage = 2;
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// A CLI11 validator for a finite number within [lo, hi] (CLI11's Range lets NaN through).
CLI::Validator finite_in(double lo, double hi, const std::string& unit) {
  std::ostringstream range;
  range << "a finite number in [" << lo << ", " << hi << "] " << unit;
  const std::string allowed = range.str();
  return CLI::Validator(
      [lo, hi, allowed](std::string& text) -> std::string {
        double value = 0.0;
        std::size_t used = 0;
        try {
          value = std::stod(text, &used);
        } catch (const std::exception&) {
          return "'" + text + "' is not a number: expected " + allowed;
        }
        if (used != text.size() || !std::isfinite(value) || value < lo || value > hi) {
          return "'" + text + "' is out of range: expected " + allowed;
        }
        return {};
      },
      allowed);
}

// Zero for values that would print as "-0.00".
double tidy(double x, double resolution) { return std::abs(x) < resolution / 2 ? 0.0 : x; }

std::string wheels_text(const omni::WheelVector& w) {
  char line[128];
  std::snprintf(line, sizeof line, "phi1 = %7.2f   phi2 = %7.2f   phi3 = %7.2f rad/s",
                tidy(w(0), 0.01), tidy(w(1), 0.01), tidy(w(2), 0.01));
  return line;
}

std::string twist_text(const omni::Twist2& t) {
  char line[128];
  std::snprintf(line, sizeof line, "vx = %7.4f m/s   vy = %7.4f m/s   omega = %7.4f rad/s",
                tidy(t.vx, 1e-4), tidy(t.vy, 1e-4), tidy(t.omega, 1e-4));
  return line;
}

// -0.0 + 0.0 is +0.0: keeps "-0.0" out of the JSON.
nlohmann::json json_of(const omni::WheelVector& w) {
  return nlohmann::json::array({w(0) + 0.0, w(1) + 0.0, w(2) + 0.0});
}
nlohmann::json json_of(const omni::Twist2& t) {
  return nlohmann::json::array({t.vx + 0.0, t.vy + 0.0, t.omega + 0.0});
}

void print_text(const omni::bench::KinematicsCheck& check, const omni::OmniGeometry& g) {
  std::printf("Kinematics check (paper section 4.2)\n");
  std::printf("geometry: r = %g m, R = %g m, wheels at %g, %g, %g deg\n", g.wheel_radius_m,
              g.base_radius_m, g.wheel_angles_rad[0] * kDegPerRad,
              g.wheel_angles_rad[1] * kDegPerRad, g.wheel_angles_rad[2] * kDegPerRad);
  std::printf("twist asked (world frame, heading %g deg): %s\n\n", check.theta_rad * kDegPerRad,
              twist_text(check.twist_W).c_str());
  std::printf("inverse kinematics, eq. 1 with the rotation corrected:\n");
  std::printf("  wheel speeds      %s\n", wheels_text(check.wheel_speeds_rad_s).c_str());
  std::printf("forward kinematics, eqs. 3-5 as the exact inverse:\n");
  std::printf("  twist recovered   %s\n", twist_text(check.twist_recovered_W).c_str());
  std::printf("  round-trip error  %.1e\n\n", check.round_trip_error);
  std::printf("the paper's printed equations (eq. 1 with diag(cos, cos, 1), eq. 5 with its sign):\n");
  std::printf("  wheel speeds      %s\n", wheels_text(check.printed_wheel_speeds_rad_s).c_str());
  std::printf("  twist recovered   %s\n", twist_text(check.printed_twist_recovered).c_str());
}

void print_json(const omni::bench::KinematicsCheck& check, const omni::OmniGeometry& g) {
  nlohmann::json out;
  out["geometry"] = {{"wheel_radius_m", g.wheel_radius_m},
                     {"base_radius_m", g.base_radius_m},
                     {"wheel_angles_deg",
                      {g.wheel_angles_rad[0] * kDegPerRad, g.wheel_angles_rad[1] * kDegPerRad,
                       g.wheel_angles_rad[2] * kDegPerRad}}};
  out["twist"] = json_of(check.twist_W);
  out["theta_deg"] = check.theta_rad * kDegPerRad;
  out["wheel_speeds_rad_s"] = json_of(check.wheel_speeds_rad_s);
  out["twist_recovered"] = json_of(check.twist_recovered_W);
  out["round_trip_error"] = check.round_trip_error;
  out["paper_printed"] = {{"wheel_speeds_rad_s", json_of(check.printed_wheel_speeds_rad_s)},
                          {"twist_recovered", json_of(check.printed_twist_recovered)}};
  std::cout << out.dump(2) << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"omni-bench: the test bench for three-omni-wheel mobile robots"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("omni-bench ") + "0.1.0");

  double vx = 0.5;
  double vy = 0.0;
  double omega = 0.0;
  double theta_deg = 0.0;
  bool as_json = false;
  CLI::App* check = app.add_subcommand(
      "check-kinematics",
      "Paper section 4.2: wheel speeds from the inverse kinematics, and the twist recovered from "
      "them by the forward kinematics. The twist is the world-frame velocity at heading --theta; "
      "at heading 0 it is the body-frame velocity of the paper's check. With no options: the "
      "paper's case (0.5, 0, 0) -> (0, -8.49, 8.49) rad/s -> (0.5, 0, 0).");
  check->add_option("--vx", vx, "world-frame velocity along x, m/s")
      ->capture_default_str()
      ->check(finite_in(-100.0, 100.0, "m/s"));
  check->add_option("--vy", vy, "world-frame velocity along y, m/s")
      ->capture_default_str()
      ->check(finite_in(-100.0, 100.0, "m/s"));
  check->add_option("--omega", omega, "yaw rate, rad/s (counter-clockwise positive)")
      ->capture_default_str()
      ->check(finite_in(-1000.0, 1000.0, "rad/s"));
  check->add_option("--theta", theta_deg, "heading of the robot, deg (counter-clockwise positive)")
      ->capture_default_str()
      ->check(finite_in(-3600.0, 3600.0, "deg"));
  check->add_flag("--json", as_json,
                  "print JSON: {\"wheel_speeds_rad_s\": [3], \"twist_recovered\": [vx, vy, omega], ...}");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the error with its option
    return code == 0 ? 0 : kExitBadUsage;
  }

  try {
    if (check->parsed()) {
      const omni::OmniGeometry geometry;  // the paper's robot
      const omni::OmniKinematics kinematics(geometry);
      const auto result = omni::bench::check_kinematics(kinematics, {vx, vy, omega},
                                                        theta_deg / kDegPerRad);
      if (as_json) {
        print_json(result, geometry);
      } else {
        print_text(result, geometry);
      }
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "omni-bench: " << e.what() << '\n';
    return kExitBadUsage;
  } catch (const std::exception& e) {
    std::cerr << "omni-bench: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
