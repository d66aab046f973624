// hexfsw's log rows built from plain values: the rows of estimate.csv, control.csv and
// camera.csv (fsw/logging.h writes them) and the counters line of events.log, so that
// the flight loop hands over what it computed and never fills a row field by field.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "fsw/board_units.h"
#include "fsw/control/flatness.h"
#include "fsw/control/trajectory.h"
#include "fsw/estimation/estimator.h"
#include "fsw/fc_session.h"
#include "fsw/flight_manager.h"
#include "fsw/gs_client.h"
#include "fsw/logging.h"

namespace hexsim::fsw {

/// The estimate.csv row of `estimate` (initialised) at the frame time `t_s`: state,
/// covariance diagonal, the body x and y accelerometer innovations and the camera age.
EstimateRow MakeEstimateRow(double t_s, const EstimatorOutput& estimate);

/// The control.csv row of the frame answered at `t_s`: the `reference` tracked, the SI
/// `command`, the ExternControl `fields` sent with frame counter `frame`, and `mode`.
ControlRow MakeControlRow(double t_s, const TrajectorySample& reference,
                          const AttitudeCommand& command, const ExternControlFields& fields,
                          int frame, FlightMode mode);

/// The camera.csv row of `measurement` processed at `t_s` with the outcome `status`
/// (fused, gated, duplicate, no_clock, ...); its delay is t_s - t_img_s when the
/// measurement has a vehicle time, 0 when not.
CameraRow MakeCameraRow(double t_s, const CameraMeasurement& measurement,
                        const std::string& status);

/// Every counter of the events.log stats line, as plain values.
struct StatsLine {
  FcCounters serial;                    ///< the FlightCtrl session's counters
  uint64_t serial_rx_rejected = 0;      ///< serial frames the decoder rejected
  uint64_t serial_rx_undecodable = 0;   ///< well-framed serial messages that did not decode
  GsCounters gs;                        ///< the Ground Station link's counters
  uint64_t gs_rejected = 0;             ///< Ground Station packets the decoder rejected
  wire::gs::DecoderStats gs_decoder;    ///< ... by reason
  wire::LinkStats gs_link;              ///< the listener's connection counters
  uint64_t gs_clock_steps = 0;          ///< steps of the Ground Station clock seen by the time sync
  EstimatorCounters estimator;          ///< the estimator's counters
  uint64_t ground_anchors = 0;          ///< camera re-anchorings at rest
  std::optional<double> gs_offset_s;    ///< the Ground Station clock offset, when known [s]
};

/// The stats line text: "D=.. b=.. B=.. B_missing=.. B_unexpected=.. d_renewals=..
/// rx_rejected=.. rx_undecodable=.. poses=.. pose_duplicates=.. pose_no_clock=..
/// gs_rejected=.. sync_replies=.. gs_clock_steps=.. triggers=.. cam_fused=..
/// cam_gated=.. cam_stale=.. imu_hiccups=.. acc_gated=.. ground_anchors=..
/// gs_unsigned=.. gs_bad_mac=.. gs_replayed=.. gs_stale=.. gs_rate_limited=..
/// gs_bad_crc=.. gs_sync_unsolicited=.. gs_newcomers_dropped=.. gs_connections_refused=..
/// gs_peer_replacements=..", then
/// " gs_offset_s=" with 6 decimals when the offset is known.
std::string FormatStatsLine(const StatsLine& stats);

}  // namespace hexsim::fsw
