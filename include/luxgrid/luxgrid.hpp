#pragma once
/// \file luxgrid.hpp
/// The whole public API of luxgrid. No OpenCL, JSON or GL header is reachable from here.
#include <luxgrid/devices.hpp>
#include <luxgrid/engine.hpp>
#include <luxgrid/areas.hpp>
#include <luxgrid/error.hpp>
#include <luxgrid/glare.hpp>
#include <luxgrid/colormap.hpp>
#include <luxgrid/photometry.hpp>
#include <luxgrid/results.hpp>
#include <luxgrid/scene.hpp>
#include <luxgrid/surfaces.hpp>
#include <luxgrid/version.hpp>
