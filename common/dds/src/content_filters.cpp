#include "content_filters.hpp"

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>

#include <cstring>
#include <string>

#include "clock.h"
#include "vil/dds/participant.hpp"
#include "vil/lockstep/watermarks.hpp"

namespace vil::dds {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

// Passes the ticks on which the process named by the filter expression works.
class WorkingProcessFilter final : public fdds::IContentFilter {
 public:
  explicit WorkingProcessFilter(std::string process) : process_(std::move(process)) {}
  void set_process(std::string process) { process_ = std::move(process); }

  bool evaluate(const SerializedPayload& payload, const FilterSampleInfo& /*info*/,
                const GUID_t& /*reader*/) const override {
    // Called on the writer's or the receiving thread; each keeps its own
    // sample, so after the first ticks deserializing reuses its storage.
    thread_local msg::ClockTick tick;
    eprosima::fastcdr::FastBuffer buffer(reinterpret_cast<char*>(payload.data), payload.length);
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
    try {
      cdr.read_encapsulation();
      tick.deserialize(cdr);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return true;  // the reader receives what it cannot judge, and fails on it as on any bad sample
    }
    return lockstep::works_on_tick(tick, process_);
  }

 private:
  std::string process_;
};

class NoSampleFilter final : public fdds::IContentFilter {
 public:
  bool evaluate(const SerializedPayload& /*payload*/, const FilterSampleInfo& /*info*/,
                const GUID_t& /*reader*/) const override {
    return false;
  }
};

class ContentFilterFactory final : public fdds::IContentFilterFactory {
 public:
  ReturnCode_t create_content_filter(const char* class_name, const char* type_name, const fdds::TopicDataType* /*type*/,
                                     const char* expression, const ParameterSeq& /*parameters*/,
                                     fdds::IContentFilter*& filter) override {
    if (std::strcmp(class_name, kNoSampleFilter) == 0) {
      if (filter == nullptr) filter = new NoSampleFilter();
      return ReturnCode_t::RETCODE_OK;
    }
    if (std::strcmp(class_name, kWorkingProcessFilter) != 0 || std::strcmp(type_name, "vil::msg::ClockTick") != 0 ||
        expression == nullptr || *expression == '\0') {
      return ReturnCode_t::RETCODE_BAD_PARAMETER;
    }
    if (filter != nullptr) {
      static_cast<WorkingProcessFilter*>(filter)->set_process(expression);
    } else {
      filter = new WorkingProcessFilter(expression);
    }
    return ReturnCode_t::RETCODE_OK;
  }

  ReturnCode_t delete_content_filter(const char* class_name, fdds::IContentFilter* filter) override {
    if (std::strcmp(class_name, kNoSampleFilter) == 0) {
      delete static_cast<NoSampleFilter*>(filter);
    } else {
      delete static_cast<WorkingProcessFilter*>(filter);
    }
    return ReturnCode_t::RETCODE_OK;
  }
};

}  // namespace

fdds::IContentFilterFactory& content_filter_factory() {
  static ContentFilterFactory factory;
  return factory;
}

}  // namespace vil::dds
