#pragma once

#include <cstddef>
#include <string>

#include "ridgeline/grid/Expected.hpp"

namespace ridgeline::report {

//! Limits of the report page.
struct ReportParams {
  //! Most points per curve of the profile plot; longer routes are reduced by min/max decimation,
  //! which keeps every peak and trough of each curve [points].
  std::size_t max_plot_points{1000};
  //! Images larger than this are left out of the page (and named in its notes) [bytes].
  std::size_t max_image_bytes{std::size_t{8} << 20};
  //! Most rows of the events table (the rest are counted in a closing row) and most event markers
  //! in the profile plot [rows].
  std::size_t max_event_rows{500};
  //! The run directory the header names; empty: run_dir. A run writes its report in a staging
  //! folder before renaming it, and names the final directory here.
  std::string run_dir_name;
};

/**
 * Builds report.html for a run directory (the run-directory contract in docs/simulation.md, "Run directory"): one
 * self-contained HTML page (inline CSS, PNGs as data: URIs, an inline SVG plot, no scripts and no
 * external references) with
 * - a title with the run's name and a status badge (green when `status` is `reached`, red
 *   otherwise, with `reason`),
 * - the images summary.png, run.png, frames/summary.png, the first, middle and last
 *   frames/frame_NNN.png and every PNG in grid/,
 * - a metrics table of every top-level scalar of run.json, with units from the key suffix
 *   (_m, _s, _deg, _mps, _us; null shown as an em dash),
 * - a plot of elevation [m], slope [deg] and speed [m/s] against the distance driven [m]
 *   (see read_route_profile()),
 * - the events of events.json, the `timings` and the `parameters` (flattened to dotted keys).
 * run.json is required; every other file and every key is optional and only omits its part.
 * Errors: kIo when run_dir or run.json cannot be read, kParse naming the file and line when
 * run.json, events.json, trajectory.csv or a grid is malformed.
 */
Expected<std::string> build_run_report(const std::string& run_dir, const ReportParams& params = {});

//! build_run_report() written to run_dir/report.html, atomically (see AtomicFile).
Status write_run_report(const std::string& run_dir, const ReportParams& params = {});

}  // namespace ridgeline::report
