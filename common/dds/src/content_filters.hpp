#pragma once

// The project's DDS content filters (kWorkingProcessFilter, kNoSampleFilter).

#include <fastdds/dds/topic/IContentFilterFactory.hpp>

namespace vil::dds {

// Every participant registers it for both classes: a reader's participant to create its
// filter, a writer's to evaluate the filters of its readers before it sends.
eprosima::fastdds::dds::IContentFilterFactory& content_filter_factory();

}  // namespace vil::dds
