// The main rotor's drivetrain (docs/model.md § Drivetrain; HelicopterParams::drivetrain): the ESC,
// the DC motor on the shaft and the rotor-speed dynamics of each drivetrain.
//
// DC motor: the ESC maps the (servoed) rotor-speed command Omega_c to the voltage
// V = k Omega_c + R_m Q_hover(Omega_c) / k in [0, battery_voltage] (the voltage that holds
// Omega_c in calm hover); the motor's torque Q_m = k (V - k Omega) / R_m turns the rotor,
// I_r (Omega' - r') = Q_m - Q_mr, and its reaction is what the fuselage feels. Ideal: Omega
// follows its command with the lag rotor_speed_tau and the fuselage feels Q_mr.
#pragma once

#include "model/params.hpp"

namespace snaphover {

// The ESC's output voltage for the rotor-speed command, V.
double esc_voltage(const HelicopterParams& p, const RotorConstants& k, double rotor_speed_command);

// The rotor-speed command for which the (unclamped) ESC puts out `voltage`: the positive root of
// V = k Omega_c + (R_m q / k) Omega_c^2 (Q_hover = q Omega^2).
double esc_command(const HelicopterParams& p, const RotorConstants& k, double voltage);

// The motor's torque on the shaft at voltage V and rotor speed omega, Q_m = k (V - k Omega) / R_m, N m.
inline double motor_torque(const HelicopterParams& p, const RotorConstants& k, double voltage, double omega) {
  return p.motor_constant * (voltage - p.motor_constant * omega) / k.motor_resistance;
}

// The motor's current, (V - k Omega) / R_m, A.
inline double motor_current(const HelicopterParams& p, const RotorConstants& k, double voltage, double omega) {
  return (voltage - p.motor_constant * omega) / k.motor_resistance;
}

// The voltage that holds the rotor at omega against the aerodynamic torque Q_mr (Q_m = Q_mr):
// V = k Omega + R_m Q_mr / k.
inline double steady_motor_voltage(const HelicopterParams& p, const RotorConstants& k, double omega,
                                   double rotor_torque) {
  return p.motor_constant * omega + k.motor_resistance * rotor_torque / p.motor_constant;
}

// Omega' of the DC motor: I_r (Omega' - r') = Q_m - Q_mr, given the fuselage's yaw acceleration r'.
inline double motor_rotor_acceleration(const HelicopterParams& p, double yaw_acceleration, double motor_torque,
                                       double rotor_torque) {
  return yaw_acceleration + (motor_torque - rotor_torque) / p.rotor_inertia;
}

// Omega' of the ideal drivetrain (and of the trim's steady shaft): (Omega_c - Omega) / rotor_speed_tau.
inline double lagged_rotor_acceleration(const HelicopterParams& p, double rotor_speed_command, double omega) {
  return (rotor_speed_command - omega) / p.rotor_speed_tau;
}

}  // namespace snaphover
