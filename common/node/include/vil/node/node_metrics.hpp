#pragma once

#include "vil/artifacts/node_metrics.hpp"
#include "vil/dds/participant.hpp"

namespace vil::node {

// A reader's entry of the metrics file.
artifacts::TopicMetrics topic_metrics_of(const dds::ReaderBase& reader);

}  // namespace vil::node
