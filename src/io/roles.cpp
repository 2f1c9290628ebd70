#include "csg/io/roles.hpp"

#include <algorithm>

#include "csg/words.hpp"

namespace csg::io {

const std::vector<std::string>& default_pickup_categories() {
  // The keys and aliases of data/knowledge/categories.json whose role is "movable"
  // (IoRoles.DefaultListIsTheShippedKnowledgeBase keeps the two equal).
  static const std::vector<std::string> list = {"aerosol can", "aerosol cans", "alarm clock", "alcohol",
      "aluminium foil", "aluminum foil", "apple", "apple juice", "apples", "arrow", "arrow head", "arrowhead", "arrows",
      "ashtray", "ashtrays", "attache case", "avocado", "avocados", "award", "awards", "ax", "axe", "axes",
      "baby buggy", "baby seat", "baby seats", "baby stroller", "backpack", "backpack bag", "badge", "badges", "bag",
      "bagel", "bagels", "bags", "ball", "ballpoint pen", "balls", "banana", "bananas", "bank card", "banknote",
      "banknotes", "bar of soap", "baseball", "baseball bat", "baseball cap", "baseball card", "baseball glove",
      "baseball gloves", "baseball mitt", "basket ball", "basketball", "basketball card", "bat", "bath towel",
      "bathing suit", "bathrobe", "beanie", "beauty products", "beer bottle", "beer bottles", "beer can", "beer mug",
      "bell pepper", "bell peppers", "belt", "belt buckle", "belts", "beverage", "beverages", "bicycle helmet",
      "bike helmet", "billfold", "bin bag", "binder", "binders", "binoculars", "birthday cake", "blade", "blanket",
      "blankets", "blender", "block", "blocks", "blow dryer", "board eraser", "board game", "board games", "bobbin",
      "bobby pin", "bobby pins", "body lotion", "bone", "bones", "book", "bookmark", "bookmarks", "books", "boomerang",
      "booster seat", "boot", "boots", "bottle", "bottle cap", "bottle caps", "bottle of wine", "bottle opener",
      "bottle openers", "bottle stopper", "bottles", "bow weapon", "bowl", "bowler hat", "bowling pin", "bowls", "box",
      "box of tissues", "boxes", "bracelet", "bracelets", "bread", "bread roll", "bread rolls", "breakfast cereal",
      "briefcase", "briefcases", "broccoli", "broom", "brooms", "bucket", "buckets", "building blocks", "bun",
      "bunch of grapes", "buns", "burger", "burgers", "business card", "business cards", "bust", "butter knife", "cake",
      "cakes", "calculator", "calculators", "camcorder", "camcorders", "camera lens", "camera lenses",
      "camping lantern", "can", "candelabra", "candies", "candle", "candle holder", "candle holders", "candles",
      "candlestick", "candlesticks", "candy", "candy bar", "candy bars", "candy cane", "candy canes", "cane", "canes",
      "canister", "canisters", "cannister", "cans", "cantaloup", "cantaloupe", "canteen", "cap", "cap headwear",
      "car seat", "card", "cardboard box", "cards", "carrying case", "carton", "cartons", "case",
      "case of water bottles", "cases", "cash", "cassette", "cassette player", "cassette players", "cassette tape",
      "cassettes", "catsup", "cauldron", "cauliflower", "cd", "cd case", "cd cases", "cell phone", "cellphone",
      "cellular telephone", "centerpiece", "cereal", "cereal box", "cereals", "chain", "chains", "chalice", "character",
      "charger", "charging cable", "checkerboard", "chef knife", "chess set", "chessboard", "chili", "chili pepper",
      "chili peppers", "chili vegetable", "chilli", "chips", "chisel", "chisels", "chocolate", "chocolate bar",
      "chocolate milk", "chopping board", "chopstick", "chopsticks", "cigar", "cigar box", "cigar boxes", "cigarette",
      "cigarette case", "cigarette lighter", "cigarette pack", "cigarettes", "cigars", "circuit board",
      "circuit boards", "clamp", "clamps", "cleaning brush", "cleaning cloth", "clock radio", "cloth", "clothes",
      "clothes hanger", "clothes iron", "clothing", "club", "clutch bag", "coaster", "coasters", "coat", "coat hanger",
      "coats", "coconut", "coconuts", "coffee carafe", "coffee cup", "coffee grinder", "coffee kettle", "coffee mill",
      "coffee mug", "coffee pot", "coffeepot", "coins", "collar", "cologne", "colored pencils", "coloring material",
      "colouring pencils", "comb", "compact disc", "compass", "compasses", "computer keyboard", "computer mouse",
      "conditioner", "console", "container", "containers", "control", "controller", "controllers", "cookie", "cookies",
      "cooking pot", "cooking utensil", "cork", "cork bottle plug", "corkscrew", "corkscrews", "cosmetic", "cosmetics",
      "couch cushions", "crayon", "crayons", "credit card", "crisp potato chip", "crisps", "crowbar", "crowbars",
      "cube", "cucumber", "cucumbers", "cup", "cups", "cushion", "cushions", "cut flowers", "cutting board", "dagger",
      "dart", "darts", "denture", "dentures", "desk phone", "detergent", "diaper", "diapers", "dinner plate", "disc",
      "dish", "dish sponge", "dishes", "disk", "diskette", "documents", "dog bone", "dog collar", "dog collars", "doll",
      "dollar", "dollars", "dolls", "donut", "donuts", "dough", "doughnut", "doughnuts", "dressing gown", "drill",
      "drills", "drink", "drinking glass", "drinks", "dry eraser", "duck", "duffel bag", "dumbbell", "dumbbells",
      "dumbell", "dust pan", "dustpan", "earphone", "earphones", "eclair", "eclairs", "egg", "egg beater", "eggbeater",
      "eggs", "electric drill", "electric mixer", "electric shaver", "envelope", "envelopes", "exercise book",
      "external hard drive", "eyeglass", "eyeglasses", "false teeth", "felt tip pen", "fiddle", "figure", "figures",
      "figurine", "first aid box", "first aid kit", "first aid kits", "fish", "fish fillet", "fishing pole",
      "fishing rod", "fishing rods", "flashlight", "flashlights", "flask", "flip flop", "flip flop sandal",
      "flip flops", "floor mop", "floppy disk", "floppy disks", "flower", "flower arrangement", "flower vase",
      "flowers", "flying disc", "foil", "folder", "food", "food container", "food mixer", "food storage container",
      "foods", "foot stool", "football", "football american", "football card", "football helmet", "footrest",
      "footstool", "fork", "forks", "fossil", "fossils", "fragrance", "french fries", "fridge magnet", "fridge magnets",
      "fries", "frisbee", "frisbees", "fruit", "fruit juice", "fruits", "frying pan", "game", "game card",
      "game cartridge", "game cartridges", "game console", "game consoles", "game controller", "game controllers",
      "gamepad", "games", "garbage bag", "garlic", "garlic bulb", "garments", "gift", "gift box", "gifts", "ginger",
      "ginger root", "glass", "glass bottle", "glass drink container", "glass jar", "glassbottle", "glasses", "glove",
      "gloves", "goblet", "goggles", "golf ball", "golf club", "golf clubs", "gooseneck kettle", "gourd", "gourds",
      "gps", "gps device", "gps navigator", "grape", "grapes", "gravy boat", "grenade", "grinder", "guitar",
      "guitar case", "guitars", "hair brush", "hair clip", "hair clips", "hair dryer", "hair pin", "hairbrush",
      "hairdryer", "hairpin", "hairpins", "hamburger", "hamburgers", "hammer", "hammers", "hand axe", "hand lotion",
      "hand saw", "hand soap", "hand tool", "hand towel", "hand weight", "handbag", "handheld game console",
      "handheld gaming console", "handsaw", "hanger", "hangers", "hard disk", "hard drive", "hard drives",
      "hardback book", "hat", "hatbox", "hatchet", "hats", "headphone", "headphones", "headset", "helmet", "helmets",
      "hockey stick", "hockey sticks", "hot dog", "hot dogs", "hotdog", "hotdogs", "house key", "house slippers",
      "humidor", "ice cream", "ice pop", "ice skate", "ice skates", "icecream", "id badge", "id card", "id cards",
      "identity card", "ikea bag", "instrument", "instrument case", "instruments", "ipad", "ipod", "ipods", "iron",
      "jacket", "jackets", "jackknife", "jam", "jam jar", "jams", "jar", "jars", "jelly", "jewel case", "jewellery",
      "jewelry", "joystick", "joysticks", "jug", "juice", "juices", "jumper", "ketchup", "ketchup bottle", "kettle",
      "key", "key card", "key chain", "key ring", "keyboard", "keycard", "keychain", "keypad", "keyring", "keys",
      "kick scooter", "kitchen canister", "kitchen knife", "kitchen roll", "kitchen sponge", "kitchen timer",
      "kitchen utensil", "kitchen utensils", "kiwi", "kiwi fruit", "kiwifruit", "kiwis", "knife", "label", "labels",
      "ladle", "landline phone", "lantern", "lanterns", "laptop", "laptop bag", "laptop computer", "laundry detergent",
      "lego", "lego bricks", "lemon", "lemons", "lens", "lenses", "lettuce", "lettuce head", "lid", "lids",
      "light saber", "lighter", "lighters", "lightsaber", "lipstick", "lipsticks", "liquid soap", "liquor",
      "liquor bottle", "loaf", "loaf of bread", "lollipop", "lollipops", "lotion", "lotions", "luggage", "lunch box",
      "lunchbox", "magazine", "magazines", "magnet", "magnets", "make up", "makeup", "mallet", "mallets", "mango",
      "mangoes", "mangos", "map", "maps", "marker", "marker pen", "markers", "meat grinder", "medal", "medallion",
      "medallions", "medals", "medication", "medications", "medicine", "medicines", "melon", "melons", "messenger bag",
      "mic", "mice", "microphone", "microphones", "milk", "milk can", "milk carton", "milkshake", "mincer", "mister",
      "mixer", "mobile phone", "modem", "modems", "money", "money box", "mop", "mortar", "mortar and pestle", "mouse",
      "mouse computer equipment", "mouse pad", "mouse pads", "mousepad", "mousepads", "mp 3 player", "muffin",
      "muffins", "mug", "music instrument case", "music player", "music players", "musical instrument", "nail", "nails",
      "napkin", "napkins", "nappies", "nappy", "necklace", "necklaces", "needle", "needles", "newspaper", "noodle",
      "noodles", "notebook", "notebook computer", "notebooks", "notepad", "oil lamp", "oil lamps", "orange",
      "orange fruit", "orange juice", "oranges", "pack of cigarettes", "pack of water bottles", "package", "packages",
      "packet", "packets", "paddle", "paddles", "pail", "pair of scissors", "pan", "pan for cooking", "pancake",
      "pancakes", "paper", "paper bag", "paper bags", "paper towel", "paper towel roll", "paper towels", "papers",
      "parcel", "parcels", "pastries", "pastry", "pcb", "peach", "peaches", "pear", "pears", "pebble", "pebbles", "pen",
      "pencil", "pencils", "pendant", "pendants", "penknife", "pens", "pepper", "pepper grinder", "pepper mill",
      "pepper shaker", "peppers", "perfume", "perfumes", "pestle", "phone", "phone charger", "phonebook",
      "phonograph record", "pick axe", "pickaxe", "pickaxes", "pie", "pies", "piggy bank", "piggy banks",
      "pile of clothes", "pill bottle", "pill bottles", "pillow", "pillows", "pills", "pineapple", "pineapples",
      "ping pong paddle", "pitcher", "pitcher vessel for liquid", "pitchfork", "pitchforks", "pizza", "pizzas",
      "plastic container", "plate", "plates", "platter", "platters", "pliers", "plunger", "plush toy", "pocket knife",
      "pocket watch", "pocketknife", "pocketknives", "pokemon card", "pop soda", "popsicle", "popsicles", "pot",
      "pot lid", "potato", "potato chips", "potatoes", "pouch", "power drill", "power tool", "pram", "present",
      "presents", "preserves", "pry bar", "pullover", "pumpkin", "pumpkins", "purse", "purses", "pushchair", "racket",
      "radio", "radio receiver", "radios", "rag", "razor", "razor blade", "razorblade", "razors", "reading glasses",
      "receipt", "receipts", "record", "records", "remote", "remote control", "reusable bottle", "ring", "ring binder",
      "rings", "robe", "robot", "rock", "rocking horse", "rocks", "roller skate", "roller skates", "rolling pin",
      "router", "router computer equipment", "routers", "rubber duck", "rubber ducks", "rubber ducky", "rucksack",
      "ruler", "rulers", "safety goggles", "salt", "salt shaker", "saltshaker", "sandal", "sandals", "sandwich",
      "sandwiches", "satchel", "satnav", "saucepan", "saucer", "saucers", "sausage", "sausages", "saw", "saws", "sax",
      "saxophone", "saxophones", "school bag", "scissors", "scooter", "scooters", "screwdriver", "screwdrivers",
      "scrub brush", "scrubbing brush", "sculpture", "seat cushion", "serviette", "serving dish", "serving tray",
      "sewing needle", "shades", "shampoo", "shampoo bottle", "shaver", "shavers", "sheet of paper", "shirt", "shirts",
      "shoe", "shoes", "shopping bag", "shorts", "shoulder bag", "shovel", "shovels", "skate", "skates", "ski goggles",
      "skillet", "sled", "sledge", "sleds", "slipper", "slipper footwear", "slippers", "smartphone", "smoking pipe",
      "snack", "snacks", "sneaker", "sneakers", "snowboard", "snowboards", "soap", "soap bar", "soap bottle",
      "soccer ball", "sock", "socks", "soda can", "soft drink", "soup", "soup ladle", "soups", "spade", "spades",
      "spanner", "spanners", "spatula", "spectacles", "spirits", "sponge", "spool", "spool of thread", "spools",
      "spoon", "spoons", "sports card", "spray bottle", "spray can", "spray cans", "spray cleaner", "spray paint",
      "stapler", "statue", "steak", "steak food", "steak knife", "steaks", "steam iron", "stemware", "stick", "sticker",
      "stickers", "sticks", "stock pot", "stone", "stones", "storage bin", "storage bins", "storage box", "stroller",
      "strollers", "stuffed animal", "stuffed toy", "suitcase", "sunflower", "sunflowers", "sunglasses", "sweater",
      "sweaters", "sweatshirt", "sweatshirts", "sweet pepper", "sweets", "swiffer", "swim goggles", "swimsuit",
      "swimsuits", "swimwear", "sword", "syringe", "syringes", "t shirt", "table knife", "table tennis paddle",
      "table top decor", "tablespoon", "tablet", "tablet computer", "tabletop decor", "tablets", "taco", "tacos", "tag",
      "tags", "tape player", "tape recorder", "tape recorders", "tea kettle", "tea mug", "tea pot", "teacup",
      "teakettle", "teapot", "teaspoon", "teddy bear", "telephone", "tennis racket", "tennis racquet", "thermos",
      "thermos bottle", "thread", "throw", "throw blanket", "throw pillow", "timer", "timers", "tin", "tin can",
      "tin foil", "tissue box", "tissues", "toast", "toast food", "tobacco pipe", "toboggan", "toilet brush",
      "toilet paper", "toilet paper roll", "toilet paper rolls", "toilet plunger", "toilet roll", "toilet tissue",
      "tomato", "tomatoes", "tool", "tools", "toothbrush", "toothbrushes", "toothpaste", "toothpaste tube", "toothpick",
      "toothpicks", "torch", "torches", "tote", "tote bag", "towel", "towels", "toy", "toy blocks", "toy wagon", "toys",
      "trading card", "trading cards", "trash bag", "travel bag", "tray", "trays", "trophies", "trophy", "trumpet",
      "trumpets", "tupperware", "turner", "tv remote", "two way radio", "typewriter", "typewriters", "umbrella",
      "umbrellas", "unicycle", "unicycles", "urn", "utensil", "utensils", "vacuum flask", "vase", "vhs tape",
      "video camera", "video cameras", "video game", "video game console", "video games", "videotape", "videotapes",
      "vinyl record", "vinyl records", "violin", "violins", "visor", "volleyball", "waffle", "waffles", "wagon",
      "wagons", "walkie talkie", "walkie talkies", "walking cane", "walking stick", "walking sticks", "wallet", "wand",
      "washing powder", "watch", "water bottle", "water bottle case", "water bottles", "water jug", "water pitcher",
      "watering can", "watermelon", "watermelons", "weapon", "weapons", "web camera", "webcam", "webcams", "whistle",
      "whistles", "whiteboard eraser", "wifi router", "wine bottle", "wine glass", "wine glasses", "wineglass",
      "wireless router", "wooden spoon", "work gloves", "wrench", "wrenches", "wrist watch", "wristband", "wristbands",
      "wristwatch", "yoghurt", "yogurt", "yogurts"};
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
