#include "csg/io/roles.hpp"

#include <algorithm>

#include "csg/words.hpp"

namespace csg::io {

const std::vector<std::string>& default_pickup_categories() {
  // The keys and aliases of data/knowledge/categories.json whose role is "movable"
  // (IoRoles.DefaultListIsTheShippedKnowledgeBase keeps the two equal).
  static const std::vector<std::string> list = {
    "alarm clock", "aluminium foil", "aluminum foil", "apple", "apples", "backpack", "backpack bag", "bag",
    "bags", "ball", "ballpoint pen", "balls", "bank card", "bar of soap", "baseball bat", "basket ball",
    "basketball", "bat", "bath towel", "bathrobe", "beer bottle", "beer bottles", "billfold", "bin bag",
    "binder", "binders", "blanket", "blankets", "blow dryer", "board eraser", "book", "books", "boot",
    "boots", "bottle", "bottle of wine", "bottles", "bowl", "bowls", "box", "box of tissues", "boxes",
    "bread", "broom", "brooms", "bucket", "buckets", "butter knife", "candle", "candles", "cap",
    "cardboard box", "carton", "cartons", "case of water bottles", "cd", "cd case", "cd cases", "cell phone",
    "cellphone", "centerpiece", "charger", "charging cable", "chef knife", "chopping board", "cleaning brush",
    "cleaning cloth", "cloth", "clothes", "clothes hanger", "clothes iron", "clothing", "coat", "coat hanger",
    "coats", "coffee carafe", "coffee kettle", "coffee mug", "coffee pot", "comb", "compact disc",
    "computer keyboard", "computer mouse", "conditioner", "container", "containers", "cooking pot",
    "couch cushions", "credit card", "cup", "cups", "cushion", "cushions", "cutting board", "desk phone",
    "detergent", "dinner plate", "disc", "dish sponge", "documents", "dressing gown", "drinking glass",
    "dry eraser", "dumbbell", "dumbbells", "dumbell", "dust pan", "dustpan", "earphones", "egg", "eggs",
    "exercise book", "eyeglasses", "figurine", "flask", "flip flop", "flip flops", "floor mop", "flower vase",
    "foil", "folder", "food container", "food storage container", "foot stool", "footrest", "footstool",
    "fork", "forks", "frying pan", "garbage bag", "garments", "glass bottle", "glass jar", "glassbottle",
    "glasses", "gooseneck kettle", "guitar", "guitar case", "guitars", "hair brush", "hair dryer",
    "hairbrush", "hairdryer", "hand soap", "hand towel", "hand weight", "handbag", "hanger", "hangers", "hat",
    "hats", "headphone", "headphones", "headset", "house slippers", "ikea bag", "instrument case", "iron",
    "jacket", "jackets", "jar", "jars", "jewel case", "jug", "kettle", "key chain", "key ring", "keyboard",
    "keychain", "keys", "kitchen knife", "kitchen roll", "kitchen sponge", "knife", "ladle", "landline phone",
    "laptop", "laptop bag", "laptop computer", "laundry detergent", "lettuce", "lettuce head", "liquid soap",
    "loaf", "loaf of bread", "luggage", "lunch box", "magazine", "magazines", "messenger bag", "mice",
    "milk carton", "mister", "mobile phone", "mop", "mouse", "mug", "music instrument case", "napkin",
    "napkins", "newspaper", "notebook", "notebook computer", "notebooks", "notepad", "pack of water bottles",
    "pail", "pair of scissors", "pan", "paper", "paper bag", "paper bags", "paper towel", "paper towel roll",
    "paper towels", "papers", "pen", "pencil", "pencils", "pens", "pepper grinder", "pepper mill",
    "pepper shaker", "phone", "phone charger", "pile of clothes", "pillow", "pillows", "pitcher",
    "plastic container", "plate", "plates", "plunger", "plush toy", "pot", "potato", "potatoes", "purse",
    "purses", "racket", "rag", "reading glasses", "remote", "remote control", "reusable bottle",
    "ring binder", "robe", "rucksack", "salt", "salt shaker", "sandals", "saucepan", "school bag", "scissors",
    "scrub brush", "scrubbing brush", "sculpture", "seat cushion", "serviette", "serving tray", "shampoo",
    "shampoo bottle", "sheet of paper", "shirt", "shirts", "shoe", "shoes", "shopping bag", "shorts",
    "shoulder bag", "skillet", "slipper", "slippers", "smartphone", "sneaker", "sneakers", "soap", "soap bar",
    "soap bottle", "soup ladle", "spatula", "spectacles", "sponge", "spoon", "spoons", "spray bottle",
    "spray cleaner", "stapler", "statue", "steam iron", "stemware", "stock pot", "storage bin",
    "storage bins", "storage box", "stuffed animal", "stuffed toy", "suitcase", "swiffer", "t shirt",
    "table knife", "table top decor", "tablespoon", "tabletop decor", "tea kettle", "tea mug", "teaspoon",
    "teddy bear", "telephone", "tennis racket", "tennis racquet", "thermos", "throw", "throw blanket",
    "throw pillow", "tin foil", "tissue box", "tissues", "toilet brush", "toilet paper", "toilet paper roll",
    "toilet paper rolls", "toilet plunger", "toilet roll", "toilet tissue", "tomato", "tomatoes",
    "toothbrush", "toothbrushes", "toothpaste", "toothpaste tube", "tote", "tote bag", "towel", "towels",
    "toy", "toys", "trash bag", "travel bag", "tray", "trays", "tupperware", "turner", "tv remote",
    "umbrella", "umbrellas", "vacuum flask", "vase", "wallet", "washing powder", "watch", "water bottle",
    "water bottle case", "water bottles", "water jug", "water pitcher", "watering can", "whiteboard eraser",
    "wine bottle", "wine glass", "wine glasses", "wrist watch", "wristwatch",
  };
  return list;
}

std::optional<Role> default_category_role(std::string_view category) {
  const auto& list = default_pickup_categories();
  auto known = [&](const std::string& name) { return std::binary_search(list.begin(), list.end(), name); };
  const std::string w = words_of(category);
  if (w.empty()) return std::nullopt;
  if (known(w)) return Role::movable;
  // Label spaces and annotators often use plurals ("books"); the list holds the keys' spelling.
  if (w.size() > 1 && w.back() == 's') {
    if (known(w.substr(0, w.size() - 1))) return Role::movable;
    if (w.size() > 2 && w[w.size() - 2] == 'e' && known(w.substr(0, w.size() - 2))) return Role::movable;
  }
  return std::nullopt;
}

std::optional<Role> category_role(const CategoryRole& rule, std::string_view category) {
  return rule ? rule(category) : default_category_role(category);
}

}  // namespace csg::io
