// The equations of the radio link models (docs/CONFIG.md, "Link models"): pure functions,
// one per equation, so the world's relay and the unit tests use the same code. Decibels
// are 10 log10 of a power ratio; SNR is per symbol over the receiver bandwidth.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "swarm/config.hpp"

namespace swarm {

/// Log-distance path loss (CONFIG.md eq. L1): L(d) = L_0 + 10 n log10(d / d_0) dB, with
/// d clamped to d_0 below it (the law does not hold in the near field).
double path_loss_db(double distance_m, double l0_db, double d0_m, double exponent);

/// SNR (eq. L2): P_t - L(d) - X_sigma - N + G_p in dB, with X_sigma the shadowing draw
/// (dB, positive = extra loss) and G_p the processing gain.
double snr_db(double tx_power_dbm, double path_loss, double shadowing_db, double noise_floor_dbm,
              double processing_gain_db);

/// The Gaussian tail Q(x) = P(N(0,1) > x) = erfc(x / sqrt 2) / 2.
double q_function(double x);

/// Bit error rate (eq. L3) at a linear SNR per symbol gamma: BPSK Q(sqrt(2 gamma)), Gray
/// QPSK Q(sqrt(gamma)), Gray M-QAM (4 / log2 M)(1 - 1/sqrt M) Q(sqrt(3 gamma / (M - 1)))
/// for M = 16, 64, non-coherent binary FSK exp(-gamma / 2) / 2. At most 1/2.
double bit_error_rate(Modulation m, double snr_linear);

/// Fragments of a share of `bytes` payload at `mtu_bytes` per fragment (eq. L4):
/// ceil(bytes / MTU), at least 1.
std::size_t fragment_count(std::size_t bytes, int mtu_bytes);

/// Bytes on the air (eq. L5): the payload plus header_bytes per fragment. What the
/// bitrate cap counts.
std::size_t air_bytes(std::size_t bytes, int mtu_bytes, int header_bytes);

/// Packet error rate of one fragment of `bits` bits on the air (eq. L6), independent bit
/// errors: 1 - (1 - BER)^bits.
double fragment_error_rate(double ber, std::size_t bits);

/// Share error rate (eq. L7): a share is lost if any fragment is, so 1 - prod_i (1 -
/// PER_i) = 1 - (1 - BER)^(8 * air_bytes): the header bits count, which makes the count
/// of fragments matter.
double share_error_rate(double ber, std::size_t bytes, int mtu_bytes, int header_bytes);

/// Gilbert-Elliott steady state (eq. L8): P(bad) = p / (p + r).
double ge_bad_fraction(double p, double r);
/// Gilbert-Elliott mean loss (eq. L9): (r (1 - k) + p (1 - h)) / (p + r).
double ge_mean_loss(double p, double r, double h, double k);
/// Mean length of a bad period in steps (eq. L10): 1 / r (geometric sojourn).
double ge_mean_bad_steps(double r);

/// A standard normal from two uniforms in [0, 1) (Box-Muller, the cosine branch): the
/// shadowing draw, from the counter-based generator.
double standard_normal(double u1, double u2);

/// Per step a link's bitrate cap moves bitrate_bps * dt_s / 8 bytes (eq. L11).
double bytes_per_step(double bitrate_bps, double dt_s);

}  // namespace swarm
