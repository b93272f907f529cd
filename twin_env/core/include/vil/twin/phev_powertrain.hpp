#pragma once

namespace vil::twin {

// The "truth" powertrain of the virtual Hyundai Ioniq Plug-In Hybrid, richer
// than the planner's two-parameter model (paper eq. 2): a parallel hybrid
// whose engine follows a Willans-line fuel model with friction and pumping
// losses tied to engine speed (engine speed follows road speed through the
// transmission), an on/off rule with electric launch and fuel cut-off, a
// motor/generator with inverter losses, blended regenerative braking with
// partial recovery, a battery with internal resistance, and an auxiliary
// load. It produces what the paper's sensors measure: fuel power (fuel-flow
// meter) and battery voltage and current.
struct PowertrainParams {
  // Engine: Kappa 1.6 GDi Atkinson, 1580 cc, 77 kW at 5700 rpm, peak brake
  // thermal efficiency 40 % (Hyundai Ioniq press kit, 2016).
  double engine_max_power_w = 77'000.0;
  double engine_displacement_m3 = 1.580e-3;
  // Willans line: fuel power = (brake power + friction power) / marginal
  // efficiency; marginal (indicated) efficiency of a modern Atkinson engine
  // about 0.40 (Heywood, Internal Combustion Engine Fundamentals, ch. 13).
  double engine_marginal_efficiency = 0.40;
  // Friction plus part-load pumping mean effective pressure, ~2 bar at
  // 1500-2500 rpm (Heywood, fig. 13-10, with the pumping loop at light load).
  double engine_loss_mep_pa = 2.0e5;
  // Engine speed per road speed in the upper gears of the 6-speed DCT:
  // 50 km/h at about 1800 rpm (estimate from the Ioniq's gear ratios 3.867
  // final drive, 5th gear 0.77... and 0.317 m tyre radius gives ~1750 rpm).
  double engine_radps_per_mps = 13.6;
  // Lowest engine speed while it drives the car: a DCT upshifts at about
  // 1500 rpm in gentle driving, so low road speeds run in low gears.
  double engine_min_driving_radps = 157.0;
  // On/off rule: electric launch and creep below this speed unless the
  // driver demands more than the electric drive gives; fuel cut when braking.
  double electric_launch_below_mps = 5.5;  // ~20 km/h
  double engine_on_above_demand_w = 30'000.0;
  // Fuel to restart a warm engine (cranking, enrichment until stable):
  // about 1 g, or roughly ten seconds of idling (Argonne National
  // Laboratory, "Idling reduction", fact sheet).
  double engine_restart_fuel_g = 1.0;
  // Motor: 44.5 kW permanent-magnet synchronous motor (Hyundai spec sheet);
  // motor plus inverter efficiency about 0.90 (typical PMSM drive).
  double motor_max_power_w = 44'500.0;
  double motor_efficiency = 0.90;
  // Motor assist: above this shaft power the motor adds to the engine (the
  // Ioniq's parallel hybrid assists in acceleration; estimate).
  double motor_assist_above_w = 20'000.0;
  double transmission_efficiency = 0.95;
  // Regenerative braking: the share of braking power taken by the motor
  // (brake blending; friction brakes take the rest), and none below a
  // crawling speed where friction brakes stop the car.
  double regen_share = 0.60;  // real-world blending recovers 50-70 % of braking energy at the motor
  double regen_min_speed_mps = 2.0;
  // Battery: 8.9 kWh lithium-ion polymer, 360 V nominal (Hyundai spec
  // sheet); internal resistance estimated for a 96-cell pack.
  double battery_open_circuit_v = 360.0;
  double battery_resistance_ohm = 0.10;
  // Auxiliary load on the high-voltage bus: 12 V loads, HVAC fan and the
  // research equipment (computers, sensors, DSRC unit); estimate.
  double auxiliary_power_w = 1'200.0;
  double wheel_radius_m = 0.317;
};

struct PowertrainOutput {
  double fuel_power_w = 0.0;
  double battery_voltage_v = 0.0;
  double battery_current_a = 0.0;  // positive: discharging
  double battery_power_w = 0.0;    // voltage x current
  bool engine_on = false;
};

// Fuel power and battery power for a wheel torque at a road speed, in
// steady state (no restart fuel).
PowertrainOutput powertrain_power(const PowertrainParams& p, double wheel_torque_nm, double speed_mps);

// The powertrain over time: adds the restart fuel each time the engine starts.
class PhevPowertrain {
 public:
  explicit PhevPowertrain(const PowertrainParams& p) : p_(p) {}
  PowertrainOutput step(double dt_s, double wheel_torque_nm, double speed_mps);
  const PowertrainParams& params() const { return p_; }

 private:
  PowertrainParams p_;
  bool engine_on_ = false;
};

constexpr double kGasolineLowerHeatingValueJPerG = 42'600.0;
constexpr double kJoulesPerUsGallonEquivalent = 33.7 * 3.6e6;  // EPA: 1 US gallon of gasoline = 33.7 kWh
constexpr double kMetresPerMile = 1609.344;

// Miles per gallon equivalent of a trip: distance over (fuel + battery) energy.
double mpge(double distance_m, double energy_j);

}  // namespace vil::twin
