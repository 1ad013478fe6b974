#include "swarm/radio.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarm {

double path_loss_db(double distance_m, double l0_db, double d0_m, double exponent) {
  return l0_db + 10.0 * exponent * std::log10(std::max(distance_m, d0_m) / d0_m);
}

double snr_db(double tx_power_dbm, double path_loss, double shadowing_db, double noise_floor_dbm,
              double processing_gain_db) {
  return tx_power_dbm - path_loss - shadowing_db - noise_floor_dbm + processing_gain_db;
}

double q_function(double x) { return 0.5 * std::erfc(x / std::numbers::sqrt2); }

double bit_error_rate(Modulation m, double g) {
  g = std::max(g, 0.0);
  double ber = 0.5;
  switch (m) {
    case Modulation::Bpsk: ber = q_function(std::sqrt(2 * g)); break;
    case Modulation::Qpsk: ber = q_function(std::sqrt(g)); break;
    case Modulation::Qam16: ber = (4.0 / 4.0) * (1 - 1 / 4.0) * q_function(std::sqrt(3 * g / 15)); break;
    case Modulation::Qam64: ber = (4.0 / 6.0) * (1 - 1 / 8.0) * q_function(std::sqrt(3 * g / 63)); break;
    case Modulation::Fsk: ber = 0.5 * std::exp(-g / 2); break;
  }
  return std::min(ber, 0.5);
}

std::size_t fragment_count(std::size_t bytes, int mtu_bytes) {
  const auto mtu = static_cast<std::size_t>(mtu_bytes);
  return std::max<std::size_t>(1, (bytes + mtu - 1) / mtu);
}

std::size_t air_bytes(std::size_t bytes, int mtu_bytes, int header_bytes) {
  return bytes + fragment_count(bytes, mtu_bytes) * static_cast<std::size_t>(header_bytes);
}

double fragment_error_rate(double ber, std::size_t bits) {
  // -expm1(bits * log1p(-ber)): exact for tiny BER, where 1 - (1 - ber)^bits cancels.
  return -std::expm1(static_cast<double>(bits) * std::log1p(-ber));
}

double share_error_rate(double ber, std::size_t bytes, int mtu_bytes, int header_bytes) {
  return fragment_error_rate(ber, 8 * air_bytes(bytes, mtu_bytes, header_bytes));
}

double ge_bad_fraction(double p, double r) { return p + r > 0 ? p / (p + r) : 0.0; }

double ge_mean_loss(double p, double r, double h, double k) {
  const double bad = ge_bad_fraction(p, r);
  return (1 - bad) * (1 - k) + bad * (1 - h);
}

double ge_mean_bad_steps(double r) { return 1 / r; }

double standard_normal(double u1, double u2) {
  return std::sqrt(-2 * std::log(1 - u1)) * std::cos(2 * std::numbers::pi * u2);  // 1 - u1 in (0, 1]
}

double bytes_per_step(double bitrate_bps, double dt_s) { return bitrate_bps * dt_s / 8; }

}  // namespace swarm
