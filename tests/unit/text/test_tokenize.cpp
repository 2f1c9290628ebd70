#include <gtest/gtest.h>

#include <set>
#include <string>
#include <vector>

#include "csg/io/json.hpp"
#include "csg/text/tokenize.hpp"
#include "csg/words.hpp"
#include "csg_test.hpp"

using csg::text::normalize_name;
using csg::text::tokenize;
using V = std::vector<std::string>;

TEST(Tokenize, CamelCaseAndAcronyms) {
  EXPECT_EQ(tokenize("CounterTop"), (V{"counter", "top"}));
  EXPECT_EQ(tokenize("TVStand"), (V{"tv", "stand"}));
  EXPECT_EQ(tokenize("CD"), (V{"cd"}));
  EXPECT_EQ(tokenize("PaperTowelRoll"), (V{"paper", "towel", "roll"}));
  EXPECT_EQ(tokenize("ToiletPaperHanger"), (V{"toilet", "paper", "hanger"}));
  EXPECT_EQ(tokenize("camelCase"), (V{"camel", "case"}));
  EXPECT_EQ(tokenize("USBCable"), (V{"usb", "cable"}));
  EXPECT_EQ(tokenize("myTVRemote"), (V{"my", "tv", "remote"}));
  EXPECT_EQ(tokenize("CDs"), (V{"cds"}));
  EXPECT_EQ(tokenize("TVs and DVDs"), (V{"tvs", "and", "dvds"}));
  EXPECT_EQ(tokenize("ABC"), (V{"abc"}));
  EXPECT_EQ(tokenize("A"), (V{"a"}));
}

TEST(Tokenize, SeparatorsDigitsAndCase) {
  EXPECT_EQ(tokenize("kitchen_counter"), (V{"kitchen", "counter"}));
  EXPECT_EQ(tokenize("t-shirt"), (V{"t", "shirt"}));
  EXPECT_EQ(tokenize("Shelf2"), (V{"shelf", "2"}));
  EXPECT_EQ(tokenize("2nd floor"), (V{"2", "nd", "floor"}));
  EXPECT_EQ(tokenize("Room42b"), (V{"room", "42", "b"}));
  EXPECT_EQ(tokenize("  SOFA  "), (V{"sofa"}));
  EXPECT_EQ(tokenize("__a__b--c  d"), (V{"a", "b", "c", "d"}));
  EXPECT_EQ(tokenize(""), V{});
  EXPECT_EQ(tokenize(" ,.;!? "), V{});
  EXPECT_EQ(tokenize("Mug|-00.47|+01.15"), (V{"mug", "00", "47", "01", "15"}));
}

TEST(Tokenize, SentencesAndApostrophes) {
  EXPECT_EQ(tokenize("A mug sits under the coffee machine's spout."),
      (V{"a", "mug", "sits", "under", "the", "coffee", "machine", "spout"}));
  EXPECT_EQ(tokenize("Kitchens, on countertops; shelves (and) cabinets!"),
      (V{"kitchens", "on", "countertops", "shelves", "and", "cabinets"}));
  EXPECT_EQ(tokenize("don't"), (V{"don", "t"}));
  EXPECT_EQ(tokenize("the dogs' bed"), (V{"the", "dogs", "bed"}));
  EXPECT_EQ(tokenize("'s"), (V{"s"}));  // no word before it: not a possessive
  EXPECT_EQ(tokenize("it's small"), (V{"it", "small"}));
}

TEST(Tokenize, NonAsciiBytesStayInsideWords) {
  // "café" in UTF-8: the two bytes of é are letters, so the word is not split.
  EXPECT_EQ(tokenize("Caf\xC3\xA9 table"), (V{"caf\xC3\xA9", "table"}));
}

TEST(NormalizeName, Rule) {
  EXPECT_EQ(normalize_name("CounterTop"), "counter top");
  EXPECT_EQ(normalize_name("TVStand"), "tv stand");
  EXPECT_EQ(normalize_name("ShowerCurtain"), "shower curtain");
  EXPECT_EQ(normalize_name("CD"), "cd");
  EXPECT_EQ(normalize_name("HousePlant"), "house plant");
  EXPECT_EQ(normalize_name("kitchen_counter"), "kitchen counter");
  EXPECT_EQ(normalize_name("Shelf2"), "shelf 2");
  EXPECT_EQ(normalize_name("  trash   can "), "trash can");
  EXPECT_EQ(normalize_name("coffee table"), "coffee table");
  EXPECT_EQ(normalize_name(""), "");
  // Idempotent: a normalised name normalises to itself.
  EXPECT_EQ(normalize_name(normalize_name("ToiletPaperHanger")), "toilet paper hanger");
}

namespace {
// The 118 iTHOR object types with their normalised names, written by hand.
const std::vector<std::pair<std::string, std::string>> kIthor = {{"AlarmClock", "alarm clock"},
    {"AluminumFoil", "aluminum foil"}, {"Apple", "apple"}, {"ArmChair", "arm chair"}, {"BaseballBat", "baseball bat"},
    {"BasketBall", "basket ball"}, {"Bathtub", "bathtub"}, {"BathtubBasin", "bathtub basin"}, {"Bed", "bed"},
    {"Blinds", "blinds"}, {"Book", "book"}, {"Boots", "boots"}, {"Bottle", "bottle"}, {"Bowl", "bowl"}, {"Box", "box"},
    {"Bread", "bread"}, {"ButterKnife", "butter knife"}, {"CD", "cd"}, {"Cabinet", "cabinet"}, {"Candle", "candle"},
    {"CellPhone", "cell phone"}, {"Chair", "chair"}, {"Cloth", "cloth"}, {"CoffeeMachine", "coffee machine"},
    {"CoffeeTable", "coffee table"}, {"CounterTop", "counter top"}, {"CreditCard", "credit card"}, {"Cup", "cup"},
    {"Curtains", "curtains"}, {"Desk", "desk"}, {"DeskLamp", "desk lamp"}, {"Desktop", "desktop"},
    {"DiningTable", "dining table"}, {"DishSponge", "dish sponge"}, {"DogBed", "dog bed"}, {"Drawer", "drawer"},
    {"Dresser", "dresser"}, {"Dumbbell", "dumbbell"}, {"Egg", "egg"}, {"Faucet", "faucet"}, {"Floor", "floor"},
    {"FloorLamp", "floor lamp"}, {"Footstool", "footstool"}, {"Fork", "fork"}, {"Fridge", "fridge"},
    {"GarbageBag", "garbage bag"}, {"GarbageCan", "garbage can"}, {"HandTowel", "hand towel"},
    {"HandTowelHolder", "hand towel holder"}, {"HousePlant", "house plant"}, {"Kettle", "kettle"},
    {"KeyChain", "key chain"}, {"Knife", "knife"}, {"Ladle", "ladle"}, {"Laptop", "laptop"},
    {"LaundryHamper", "laundry hamper"}, {"Lettuce", "lettuce"}, {"LightSwitch", "light switch"},
    {"Microwave", "microwave"}, {"Mirror", "mirror"}, {"Mug", "mug"}, {"Newspaper", "newspaper"},
    {"Ottoman", "ottoman"}, {"Painting", "painting"}, {"Pan", "pan"}, {"PaperTowelRoll", "paper towel roll"},
    {"Pen", "pen"}, {"Pencil", "pencil"}, {"PepperShaker", "pepper shaker"}, {"Pillow", "pillow"}, {"Plate", "plate"},
    {"Plunger", "plunger"}, {"Poster", "poster"}, {"Pot", "pot"}, {"Potato", "potato"},
    {"RemoteControl", "remote control"}, {"RoomDecor", "room decor"}, {"Safe", "safe"}, {"SaltShaker", "salt shaker"},
    {"ScrubBrush", "scrub brush"}, {"Shelf", "shelf"}, {"ShelvingUnit", "shelving unit"},
    {"ShowerCurtain", "shower curtain"}, {"ShowerDoor", "shower door"}, {"ShowerGlass", "shower glass"},
    {"ShowerHead", "shower head"}, {"SideTable", "side table"}, {"Sink", "sink"}, {"SinkBasin", "sink basin"},
    {"SoapBar", "soap bar"}, {"SoapBottle", "soap bottle"}, {"Sofa", "sofa"}, {"Spatula", "spatula"},
    {"Spoon", "spoon"}, {"SprayBottle", "spray bottle"}, {"Statue", "statue"}, {"Stool", "stool"},
    {"StoveBurner", "stove burner"}, {"StoveKnob", "stove knob"}, {"TVStand", "tv stand"},
    {"TableTopDecor", "table top decor"}, {"TeddyBear", "teddy bear"}, {"Television", "television"},
    {"TennisRacket", "tennis racket"}, {"TissueBox", "tissue box"}, {"Toaster", "toaster"}, {"Toilet", "toilet"},
    {"ToiletPaper", "toilet paper"}, {"ToiletPaperHanger", "toilet paper hanger"}, {"Tomato", "tomato"},
    {"Towel", "towel"}, {"TowelHolder", "towel holder"}, {"VacuumCleaner", "vacuum cleaner"}, {"Vase", "vase"},
    {"Watch", "watch"}, {"WateringCan", "watering can"}, {"Window", "window"}, {"WineBottle", "wine bottle"}};
}  // namespace

TEST(NormalizeName, EveryIthorType) {
  ASSERT_EQ(kIthor.size(), 118u);
  for (const auto& [type, expected] : kIthor) EXPECT_EQ(normalize_name(type), expected) << type;
}

TEST(NormalizeName, EveryIthorTypeInTheDataIsCovered) {
  CSG_REQUIRE_DATA("ithor/rooms");
  std::set<std::string> types;
  for (const auto& e : std::filesystem::directory_iterator(csg::test::data_dir() / "ithor/rooms")) {
    const auto doc = csg::io::read_json_file(e.path().string());
    for (const auto& [id, obj] : doc.items()) types.insert(obj.at("objectType").get<std::string>());
  }
  std::set<std::string> listed;
  for (const auto& [type, name] : kIthor) listed.insert(type);
  EXPECT_EQ(types, listed);
}

TEST(NormalizeName, ProcthorAndScannetNamesAreStable) {
  // ProcTHOR-only types and ScanNet names (lower case with spaces) seen in ../shared/data.
  EXPECT_EQ(normalize_name("WashingMachine"), "washing machine");
  EXPECT_EQ(normalize_name("ClothesDryer"), "clothes dryer");
  EXPECT_EQ(normalize_name("Doorframe"), "doorframe");
  EXPECT_EQ(normalize_name("trash can"), "trash can");
  EXPECT_EQ(normalize_name("paper towel dispenser"), "paper towel dispenser");
  EXPECT_EQ(normalize_name("tv"), "tv");
}

// words_of() and is_words() take a shortcut for names that are already lower-case words: on
// every string over an alphabet that exercises each rule (case, digits, separators,
// apostrophes, UTF-8 bytes) they must agree with split_words() joined by spaces.
TEST(IsWords, AgreesWithTheFullRuleOnEveryShortString) {
  auto joined = [](const std::string& s) {
    std::string out;
    for (const std::string& w : csg::split_words(s)) out += (out.empty() ? "" : " ") + w;
    return out;
  };
  const std::string alphabet = "ab Z1_'s\xc3";
  std::vector<std::string> frontier{""};
  std::size_t checked = 0;
  for (int len = 1; len <= 5; ++len) {
    std::vector<std::string> next;
    for (const std::string& s : frontier)
      for (const char c : alphabet) next.push_back(s + c);
    for (const std::string& s : next) {
      const std::string want = joined(s);
      ASSERT_EQ(csg::words_of(s), want) << '"' << s << '"';
      ASSERT_EQ(csg::is_words(s), want == s) << '"' << s << '"';
      ++checked;
    }
    frontier = std::move(next);
  }
  EXPECT_EQ(checked, 9u + 81 + 729 + 6561 + 59049);
  EXPECT_TRUE(csg::is_words("coffee table"));
  EXPECT_FALSE(csg::is_words("coffee  table"));
  EXPECT_FALSE(csg::is_words("CoffeeTable"));
  EXPECT_TRUE(csg::is_words("shelf 2"));
  EXPECT_FALSE(csg::is_words("shelf2"));
  EXPECT_TRUE(csg::is_words(""));  // as words_of(""): an empty key is rejected by its own check
}
