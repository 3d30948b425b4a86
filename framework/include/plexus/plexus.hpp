// plexus/plexus.hpp — everything a plugin author includes: the stage API and its manifest.
// The port types live in plexus/types/*.hpp; include only those a stage uses (they pull PCL
// and Eigen headers, which are slow to compile).
#pragma once

#include "plexus/contract.hpp"
#include "plexus/error.hpp"
#include "plexus/params.hpp"
#include "plexus/plugin.hpp"
#include "plexus/results.hpp"
#include "plexus/stage.hpp"
#include "plexus/version.hpp"
