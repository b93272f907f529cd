#pragma once

#include "vil/artifacts/node_metrics.hpp"
#include "vil/node/inbound_topic.hpp"

namespace vil::node {

// A reader's entry of the metrics file.
artifacts::TopicMetrics topic_metrics_of(const InboundTopic& reader);

}  // namespace vil::node
