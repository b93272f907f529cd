// Integration: vil-rsu -> UDP (J2735 UPER) -> vil-spat-ingest -> DDS
// spat/actual -> vil-twin, which puts SUMO's actual light where the roadside
// unit says, and marks it unavailable when the feed stops.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "process_helpers.hpp"
#include "spat.h"
#include "vil/dds/cdr.hpp"
#include "vil/recording/recording.hpp"

using vil::test::bin;

namespace {

constexpr int kDomain = 67;
constexpr const char* kUdp = "127.0.0.1:47967";

struct Sample {
  std::int64_t stamp_ns;
  vil::msg::SignalState signal;
};

// The signal group 1 (main through) states of intersection I1 on `topic`, and
// whether I2 (not actual) was ever unavailable there.
std::vector<Sample> group_one_of_i1(const std::string& db, const std::string& topic, bool* i2_unavailable) {
  auto reader = vil::recording::RecordingReader::open(db);
  EXPECT_TRUE(reader) << db;
  std::vector<Sample> out;
  if (!reader) {
    return out;
  }
  (void)reader.value()->for_each(topic, [&](const vil::recording::RecordedSample& s) {
    vil::msg::Spat spat;
    EXPECT_TRUE(vil::dds::from_cdr(s.data, spat));
    for (const auto& g : spat.signals()) {
      if (g.intersection_id() == "I1" && g.signal_group() == 1) {
        out.push_back({s.source_stamp_ns, g});
      }
      if (i2_unavailable != nullptr && g.intersection_id() == "I2" && !g.available()) {
        *i2_unavailable = true;
      }
    }
    return true;
  });
  return out;
}

// The first stamp at which the phase differs from the sample before it.
std::int64_t first_phase_change(const std::vector<Sample>& samples, std::int64_t after_ns) {
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].stamp_ns > after_ns && samples[i].signal.phase() != samples[i - 1].signal.phase() &&
        samples[i - 1].signal.available() && samples[i].signal.available()) {
      return samples[i].stamp_ns;
    }
  }
  return -1;
}

}  // namespace

TEST(SpatActual, TwinLightFollowsTheRoadsideUnitAndGoesUnavailableWhenItStops) {
  const auto db = vil::test::temp_file("spat_actual", ".db");
  vil::test::remove_recording(db);
  const std::string domain = std::to_string(kDomain);
  const auto recorder = vil::test::spawn(
      {bin("vil-recorder"), "--domain", domain, "--peers", "vil-twin", "--output", db, "--duration-s", "30"},
      vil::test::temp_file("spat_actual_recorder", ".log"));
  const auto ingest =
      vil::test::spawn({bin("vil-spat-ingest"), "--domain", domain, "--listen", kUdp, "--duration-s", "30"},
                       vil::test::temp_file("spat_actual_ingest", ".log"));
  const auto twin_log = vil::test::temp_file("spat_actual_twin", ".log");
  const auto twin =
      vil::test::spawn({bin("vil-twin"), "--domain", domain, "--mode", "realtime", "--peers", "vil-twin", "--scenario",
                        "scenarios/short_actual.yaml", "--vehicle-link", "none", "--duration-s", "30"},
                       twin_log);
  // Time the RSU's plan so that J1's main green ends 12 s from now: the
  // twin (warm-up included) is running by then and sees the change.
  const double utc_s = std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  const double shift_s = std::fmod(utc_s + 12.0 - 27.0, 80.0);  // J1: offset 0, green 0..27 s of an 80 s cycle
  const auto rsu = vil::test::spawn({bin("vil-rsu"), "--destination", kUdp, "--signal-plan",
                                     std::string(VIL_DEPLOY_DIR) + "/scenarios/corridor_1km/signal_plan.yaml",
                                     "--lights", "J1", "--shift-s", std::to_string(shift_s), "--duration-s", "18"},
                                    vil::test::temp_file("spat_actual_rsu", ".log"));
  EXPECT_EQ(vil::test::wait_exit(rsu, 40), 0);
  EXPECT_EQ(vil::test::wait_exit(twin, 60), 0) << vil::test::read_file(twin_log);
  EXPECT_EQ(vil::test::wait_exit(ingest, 60), 0);
  EXPECT_EQ(vil::test::wait_exit(recorder, 60), 0);

  bool i2_unavailable = false;
  const auto actual = group_one_of_i1(db, "spat/actual", nullptr);
  const auto twin_spat = group_one_of_i1(db, "spat", &i2_unavailable);
  ASSERT_GT(actual.size(), 20U);
  ASSERT_GT(twin_spat.size(), 20U);

  // From the first twin sample that agrees with the latest report (DDS
  // discovery decides when the twin's reader first hears the adapter), every
  // twin sample while the feed runs agrees with the latest report.
  std::size_t compared = 0;
  std::int64_t synced_at = -1;
  for (const auto& t : twin_spat) {
    const Sample* latest = nullptr;
    for (const auto& a : actual) {
      latest = a.stamp_ns <= t.stamp_ns ? &a : latest;
    }
    if (latest == nullptr || t.stamp_ns - latest->stamp_ns > 200'000'000) {
      continue;
    }
    const double expected = latest->signal.remaining_s() - 1e-9 * static_cast<double>(t.stamp_ns - latest->stamp_ns);
    const bool agrees =
        t.signal.phase() == latest->signal.phase() && std::fabs(t.signal.remaining_s() - expected) < 0.25;
    if (synced_at < 0 && agrees) {
      synced_at = t.stamp_ns;
    }
    if (synced_at >= 0 && expected > 0.3) {  // away from a switch, where the two may sit either side of it
      EXPECT_TRUE(agrees) << "at " << 1e-9 * static_cast<double>(t.stamp_ns - synced_at)
                          << " s after the first sync: twin " << t.signal.phase() << " " << t.signal.remaining_s()
                          << " s, report " << latest->signal.phase() << " " << expected << " s";
      EXPECT_TRUE(t.signal.available());
      ++compared;
    }
  }
  ASSERT_GT(synced_at, 0) << "the twin never followed the roadside unit";
  // The twin's spat/actual reader exists only after SUMO's warm-up, and
  // discovery follows: seconds on a loaded machine.
  EXPECT_LT(1e-9 * static_cast<double>(synced_at - actual.front().stamp_ns), 8.0);
  EXPECT_GT(compared, 30U);

  // The green-to-yellow switch of the roadside unit's plan shows in the twin within one step.
  const auto actual_change = first_phase_change(actual, 0);
  ASSERT_GT(actual_change, 0) << "the roadside unit's light never changed phase";
  const auto twin_change = first_phase_change(twin_spat, actual_change - 500'000'000);
  ASSERT_GT(twin_change, 0);
  EXPECT_NEAR(1e-9 * static_cast<double>(twin_change - actual_change), 0.0, 0.2);

  // The feed stops with the RSU: 1 s later the light's SPaT is unavailable.
  const auto last_report = actual.back().stamp_ns;
  std::int64_t unavailable_at = -1;
  for (const auto& t : twin_spat) {
    if (t.stamp_ns > last_report && !t.signal.available()) {
      unavailable_at = t.stamp_ns;
      break;
    }
    if (t.stamp_ns > last_report + 200'000'000 && t.stamp_ns < last_report + 900'000'000) {
      EXPECT_TRUE(t.signal.available()) << "unavailable too early";
    }
  }
  ASSERT_GT(unavailable_at, 0) << vil::test::read_file(twin_log);
  EXPECT_NEAR(1e-9 * static_cast<double>(unavailable_at - last_report), 1.0, 0.25);
  EXPECT_FALSE(i2_unavailable) << "I2 is not an actual light";
  vil::test::remove_recording(db);
}
