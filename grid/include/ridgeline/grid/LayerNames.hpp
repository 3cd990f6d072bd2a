#pragma once
// The names of a LayeredGrid's layers, as the terrain pipeline writes them and a grid directory
// holds them (`<name>.asc`, `<name>.tif`).

namespace ridgeline::grid {

//! Names of the layers that the terrain pipeline writes into a LayeredGrid.
namespace layers {
inline constexpr const char* kElevation = "elevation";  //!< ground height [m]
inline constexpr const char* kMin = "min";              //!< lowest sample [m]
inline constexpr const char* kMax = "max";              //!< highest sample [m]
inline constexpr const char* kCount = "count";          //!< samples in the cell
inline constexpr const char* kClutter = "clutter";      //!< obstacle height above ground, below clearance [m]
inline constexpr const char* kSlope = "slope";          //!< [deg]
inline constexpr const char* kRoughness = "roughness";  //!< plane-fit RMS residual [m]
inline constexpr const char* kStep = "step";            //!< signed step: + rise, - drop [m]
inline constexpr const char* kRise = "rise";            //!< [m]
inline constexpr const char* kDrop = "drop";            //!< [m]
inline constexpr const char* kGully = "gully";          //!< depth below both banks [m]
//! RMS residual of a dense cell's ground samples about their own plane [m] (clouds only).
inline constexpr const char* kPointRoughness = "point_roughness";
}  // namespace layers

}  // namespace ridgeline::grid
