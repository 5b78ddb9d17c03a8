/**
 * @file io/parameters.h
 * @brief Scene files: deal.II ParameterHandler with declared patterns and ranges.
 *
 * An unknown key, a value outside its pattern or range, a missing file, or an inconsistent scene
 * (a list of the wrong length for the dimension, a body naming a material that does not exist)
 * throws io::ParameterError, whose message names the file and the key; `impact` exits with code 2.
 */
#pragma once

#include "problems/scene.h"

#include <stdexcept>
#include <string>
#include <vector>

namespace dealii {
class ExceptionBase;
}

namespace io {

class ParameterError : public std::runtime_error {
public:
  using std::runtime_error::runtime_error;
};

/**
 * Read a scene from `file`, then apply `overrides` ("Section/Subsection/Key=value", top-level keys
 * as "Key=value"). If `effective` is given it receives the full parameter set as read, in .prm form.
 */
problems::Scene read_scene(const std::string& file, const std::vector<std::string>& overrides = {},
                           std::string* effective = nullptr);

/// The message of a deal.II exception, without its banner and backtrace.
std::string message_of(const dealii::ExceptionBase& e);

/// The full parameter set with its documentation, for `impact params`: a parameter file of the
/// defaults, or (`patterns`) each parameter's allowed values (its deal.II pattern) and
/// documentation.
std::string describe_parameters(bool patterns = false);

} // namespace io
