#include "app/commands.hpp"

#include <luxgrid/luxgrid.hpp>

#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

namespace luxgrid::cli {
namespace {

struct Options {
  std::string device;
  std::string photometry_file;
  bool json = false;
};
Options g_opt;

int cmd_devices() {
  const auto devices = list_devices();
  if (devices.empty()) {
    std::cerr << "luxgrid: error: no OpenCL platform is installed (run scripts/setup, which installs PoCL, the CPU OpenCL driver)\n";
    return 1;
  }
  for (const auto& d : devices) {
    std::ostringstream mem;
    mem << std::fixed << std::setprecision(1) << static_cast<double>(d.global_mem_bytes) / (1024.0 * 1024.0 * 1024.0) << " GiB";
    std::cout << "[" << d.index << "] " << d.name << "\n"
              << "    platform: " << d.platform << " (" << d.platform_version << ")\n"
              << "    type: " << d.type << ", " << d.opencl_version << ", " << d.opencl_c_version << ", driver " << d.driver_version << "\n"
              << "    compute units: " << d.compute_units << ", global memory: " << mem.str()
              << ", images: " << (d.image_support ? "yes" : "no") << "\n";
  }
  const int chosen = choose_device(devices, "");
  std::cout << "default device: [" << chosen << "] " << devices[static_cast<std::size_t>(chosen)].name << "\n";
  return 0;
}

int cmd_photometry() {
  const Photometry p = read_photometry_file(g_opt.photometry_file);
  std::cout << (g_opt.json ? photometry_to_json(p) : photometry_to_text(p)) << "\n";
  return 0;
}

}  // namespace

void register_commands(CLI::App& app) {
  app.add_subcommand("devices", "List OpenCL platforms and devices");
  auto* photometry = app.add_subcommand("photometry", "Print what an IES or EULUMDAT file holds");
  photometry->add_option("FILE", g_opt.photometry_file, "IES (.ies) or EULUMDAT (.ldt) file")->required();
  photometry->add_flag("--json", g_opt.json, "Print the contract's JSON object");
}

int run_selected(CLI::App& app) {
  if (app.got_subcommand("devices")) return cmd_devices();
  if (app.got_subcommand("photometry")) return cmd_photometry();
  return 2;
}

}  // namespace luxgrid::cli
