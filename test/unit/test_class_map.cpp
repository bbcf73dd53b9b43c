#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "semantic_places/core/class_map.h"

namespace sp = semantic_places;

namespace
{
bool contains(const std::string& text, const std::string& part)
{
  return text.find(part) != std::string::npos;
}

std::string parseError(const std::string& spec)
{
  sp::ClassMap map;
  std::string error;
  EXPECT_FALSE(sp::ClassMap::parse(spec, &map, &error)) << spec;
  return error;
}
}  // namespace

TEST(ClassMap, ParsesTheCommandLineForm)
{
  sp::ClassMap map;
  std::string error;
  ASSERT_TRUE(sp::ClassMap::parse("office=room,kitchen=room,lab=room", &map, &error)) << error;
  EXPECT_EQ(map.mapping().size(), 3u);
  EXPECT_EQ(map.apply("office"), "room");
  EXPECT_EQ(map.apply("kitchen"), "room");
  EXPECT_EQ(map.apply("corridor"), "corridor");  // not listed: identity
  EXPECT_EQ(map.apply("unlabelled"), "unlabelled");
  EXPECT_EQ(map.toString(), "kitchen=room,lab=room,office=room");
  // Spaces are ignored; a repeated identical pair is harmless; x=x is a no-op.
  ASSERT_TRUE(sp::ClassMap::parse("  stairs = corridor , stairs=corridor,room=room ", &map, &error)) << error;
  EXPECT_EQ(map.apply("stairs"), "corridor");
  EXPECT_EQ(map.apply("room"), "room");
  // The empty string is the identity map.
  ASSERT_TRUE(sp::ClassMap::parse("", &map, &error));
  EXPECT_TRUE(map.empty());
  EXPECT_EQ(map.toString(), "");
}

TEST(ClassMap, RejectsBadSyntaxWithClearMessages)
{
  EXPECT_TRUE(contains(parseError("office=room,"), "empty entry number 2"));
  EXPECT_TRUE(contains(parseError(",office=room"), "empty entry number 1"));
  EXPECT_TRUE(contains(parseError("office"), "entry 'office' has no '='"));
  EXPECT_TRUE(contains(parseError("a=b=c"), "more than one '='"));
  EXPECT_TRUE(contains(parseError("=room"), "names must be non-empty"));
  EXPECT_TRUE(contains(parseError("office="), "names must be non-empty"));
  EXPECT_TRUE(contains(parseError("meeting room=room"), "'meeting room=room'"));
  EXPECT_TRUE(contains(parseError("office=room,office=corridor"), "already mapped to 'room'"));
  EXPECT_TRUE(contains(parseError("office=room,room=space"), "chained mappings are ambiguous"));
  EXPECT_TRUE(contains(parseError("room=space,office=room"), "chained mappings are ambiguous"));
  EXPECT_TRUE(contains(parseError("unlabelled=room"), "'unlabelled' cannot be renamed"));
  // The map is unchanged after a failure.
  sp::ClassMap map;
  std::string error;
  ASSERT_TRUE(sp::ClassMap::parse("a=b", &map, &error));
  EXPECT_FALSE(sp::ClassMap::parse("c", &map, &error));
  EXPECT_EQ(map.apply("a"), "b");
}

TEST(ClassMap, ParsesTheYamlForm)
{
  sp::ClassMap map;
  std::string error;
  ASSERT_TRUE(sp::ClassMap::parseYaml("{office: room, kitchen: room}", &map, &error)) << error;
  EXPECT_EQ(map.apply("office"), "room");
  ASSERT_TRUE(sp::ClassMap::parseYaml("# GraphSPN grouping\nstairs: corridor\nprinter: unlabelled\n", &map, &error))
      << error;
  EXPECT_EQ(map.apply("stairs"), "corridor");
  EXPECT_EQ(map.apply("printer"), "unlabelled");
  ASSERT_TRUE(sp::ClassMap::parseYaml("", &map, &error));
  EXPECT_TRUE(map.empty());
  EXPECT_FALSE(sp::ClassMap::parseYaml("[office, room]", &map, &error));
  EXPECT_TRUE(contains(error, "root must be a mapping"));
  EXPECT_FALSE(sp::ClassMap::parseYaml("{office: [room]}", &map, &error));
  EXPECT_TRUE(contains(error, "plain names"));
  EXPECT_FALSE(sp::ClassMap::parseYaml("{office: room", &map, &error));
  EXPECT_TRUE(contains(error, "bad YAML"));
  EXPECT_FALSE(sp::ClassMap::parseYaml("{a: b, b: c}", &map, &error));
  EXPECT_TRUE(contains(error, "chained"));
}

TEST(ClassMap, FromArgumentAcceptsAFileInlineYamlOrCommas)
{
  const std::string path =
      (std::filesystem::temp_directory_path() / ("sp_test_class_map_" + std::to_string(::getpid()) + ".yaml")).string();
  {
    std::ofstream out(path);
    out << "lab: room\nmeeting: room\n";
  }
  sp::ClassMap map;
  std::string error;
  ASSERT_TRUE(sp::ClassMap::fromArgument(path, &map, &error)) << error;
  EXPECT_EQ(map.apply("meeting"), "room");
  std::remove(path.c_str());
  ASSERT_TRUE(sp::ClassMap::fromArgument("{toilet: room}", &map, &error)) << error;
  EXPECT_EQ(map.apply("toilet"), "room");
  ASSERT_TRUE(sp::ClassMap::fromArgument("toilet=office", &map, &error)) << error;
  EXPECT_EQ(map.apply("toilet"), "office");
  // A missing .yaml path is taken as the comma form and fails with a syntax message.
  EXPECT_FALSE(sp::ClassMap::fromArgument("/nonexistent/map.yaml", &map, &error));
  EXPECT_TRUE(contains(error, "no '='"));
  EXPECT_FALSE(sp::ClassMap::loadYamlFile("/nonexistent/map.yaml", &map, &error));
  EXPECT_TRUE(contains(error, "/nonexistent/map.yaml: cannot open"));
}

TEST(ClassMap, BuildsTheTargetClassList)
{
  sp::ClassMap map;
  std::string error;
  ASSERT_TRUE(sp::ClassMap::parse("office=room,kitchen=room,stairs=corridor,printer=unlabelled", &map, &error));
  // COLD Stockholm floor 6's classes in id order.
  const std::vector<std::string> source = {"corridor", "doorway", "office",  "kitchen", "toilet",
                                           "lab",      "meeting", "printer", "stairs"};
  const std::vector<std::string> expected = {"corridor", "doorway", "room", "toilet", "lab", "meeting"};
  EXPECT_EQ(map.targetClasses(source), expected);
  EXPECT_EQ(sp::ClassMap().targetClasses({"b", "a", "b", "unlabelled"}), (std::vector<std::string>{"b", "a"}));
  EXPECT_TRUE(sp::isValidClassName("meeting_room-2"));
  EXPECT_FALSE(sp::isValidClassName("meeting room"));
  EXPECT_FALSE(sp::isValidClassName(""));
}
