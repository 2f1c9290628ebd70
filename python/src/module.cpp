// The Python module csg._csg: thin pybind11 bindings over the library. Everything here forwards
// to a library function; results that the tools print as JSON are returned as the same JSON text
// (the Python package parses it), so Python and the tools agree byte for byte.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "csg/edge_rule.hpp"
#include "csg/error.hpp"
#include "csg/eval/links.hpp"
#include "csg/eval/statistical.hpp"
#include "csg/io/graph_json.hpp"
#include "csg/io/lines.hpp"
#include "csg/io/load.hpp"
#include "csg/io/scene_json.hpp"
#include "csg/io/spark_dsg.hpp"
#include "csg/localizer.hpp"
#include "csg/model/features.hpp"
#include "csg/pipeline/csgtl.hpp"
#include "csg/pipeline/localize.hpp"
#include "csg/search/runner.hpp"
#include "csg/text/knowledge.hpp"
#include "csg/text/target.hpp"
#include "csg/version.hpp"

namespace py = pybind11;
using namespace csg;

namespace {

// A scorer shared between Python objects (a Localizer and the evaluations that use its model).
using ScorerPtr = std::shared_ptr<ItemScorer>;  // pybind11 holders cannot be of const types

io::LoadOptions load_options(const std::string& format, const std::string& asset_db, const std::string& ithor_rooms,
    const std::string& scannet_labels, const std::string& unknown_assets, const std::string& labels,
    const std::vector<std::string>& knowledge) {
  io::LoadOptions o;
  io::check_format(format, "format");
  o.format = format;
  if (!io::parse_unknown_assets(unknown_assets, o.unknown_assets))
    throw Error(ErrorCode::usage, "", "unknown_assets", "expected import, skip or error, got '" + unknown_assets + "'");
  o.asset_db = asset_db;
  o.ithor_rooms = ithor_rooms;
  o.scannet_labels = scannet_labels;
  o.labels = labels;
  // Category roles from the knowledge base, as the tools do (tools/common/scenes.cpp); without
  // files the library's built-in list applies.
  if (!knowledge.empty())
    o.category_role = text::category_role(std::make_shared<const text::KnowledgeBase>(
        text::KnowledgeBase::load(knowledge, text::MergePolicy::error, o.limits)));
  return o;
}

EdgeRuleOptions edge_options(double d_thre, const std::string& metric, bool nearest) {
  EdgeRuleOptions e;
  if (!parse_distance_metric(metric, e.metric))
    throw Error(ErrorCode::usage, "", "metric", "unknown metric '" + metric + "'");
  if (!(d_thre > 0.0 && d_thre < 1000.0)) throw Error(ErrorCode::usage, "", "d_thre", "must be in (0, 1000) m");
  e.d_thre = d_thre;
  e.nearest_fallback = nearest;
  return e;
}

py::dict query_dict(const TargetQuery& q) {
  py::dict d;
  d["request"] = q.request;
  d["category"] = q.category;
  d["matched_by"] = text::to_string(q.matched_by);
  d["confidence"] = q.confidence;
  d["low_confidence"] = q.low_confidence;
  d["known"] = q.known;
  d["described"] = q.described;
  d["name"] = q.name;
  d["relation"] = text::to_string(q.relation);
  d["entry"] = q.entry;
  d["room_hints"] = q.room_hints;
  d["sense"] = q.sense;
  return d;
}

/// A loaded csg::Localizer (csg::Localizer::load: the tools' loader and limits). Each localization
/// runs in a fork of it, so localize() is const and thread-safe and the knowledge and scorer are
/// loaded once and shared.
class PyLocalizer {
 public:
  PyLocalizer(const std::string& vectors, const std::vector<std::string>& knowledge, const std::string& model,
      const std::string& wordnet, const std::string& name)
      : loc_(csg::Localizer::load(files(vectors, knowledge, model, wordnet, name), Limits{})) {}
  const csg::Localizer& localizer() const { return loc_; }
  const text::KnowledgeBundle& knowledge() const { return *loc_.knowledge(); }
  // pybind11 holders cannot be of const types; Python never changes a scorer.
  ScorerPtr scorer() const { return std::const_pointer_cast<ItemScorer>(loc_.scorer_ptr()); }
  std::shared_ptr<const text::KnowledgeBundle> knowledge_ptr() const { return loc_.knowledge(); }

 private:
  static LocalizerFiles files(const std::string& vectors, const std::vector<std::string>& knowledge,
      const std::string& model, const std::string& wordnet, const std::string& name) {
    LocalizerFiles f;
    f.model = model;
    f.vectors = vectors;
    f.knowledge = knowledge;
    f.wordnet = wordnet;
    f.model_name = name;
    return f;
  }
  csg::Localizer loc_;
};

/// One localization, with the session whose prepared scene it refers to (the JSON needs the grid).
struct Localized {
  std::shared_ptr<Scene> scene;
  std::shared_ptr<const csg::Localizer> session;
  LocalizeResult full;  // every item, not only the top ones
  LocalizeOptions opts;
  std::size_t top = 5;

  LocalizeResult trimmed() const {
    LocalizeResult r = full;
    if (top && r.items.size() > top) r.items.resize(top);
    return r;
  }
  std::string to_json(int indent) const {
    LocalizeOptions o = opts;
    o.top_items = top;
    o.top_regions = top;
    return csg::to_json(trimmed(), session->scene(), o).dump(indent);
  }
};

/// A graph with the scene it was built from: a graph is only ever used with that scene (its nodes
/// are indices into the scene's objects), which the scene's shared pointer also keeps alive.
struct BoundGraph {
  std::shared_ptr<const Scene> scene;
  SceneGraph graph;
};

/// Error(usage) naming `field` when the pointer a Python caller passed is None.
template <class T>
const T& need(const std::shared_ptr<T>& p, const char* field, const char* what) {
  if (!p) throw Error(ErrorCode::usage, "", field, std::string("expected ") + what + ", got None");
  return *p;
}

/// A Python argument as a C++ object, or Error(usage) naming `field` for None or another type
/// (instead of pybind11's TypeError), for the methods Python calls directly.
template <class T>
std::shared_ptr<T> arg(const py::handle& h, const char* field, const char* what) {
  const std::string got = h.is_none() ? "None" : std::string(py::str(py::type::handle_of(h).attr("__name__")));
  try {
    if (!h.is_none()) {
      if constexpr (std::is_same_v<T, TargetQuery>)
        return std::make_shared<T>(h.cast<T>());
      else
        return h.cast<std::shared_ptr<T>>();
    }
  } catch (const py::cast_error&) {
  }
  throw Error(ErrorCode::usage, "", field, std::string("expected ") + what + ", got " + got);
}

/// Error(usage) unless `g` was built from `scene` (the same object, not an equal copy).
const SceneGraph& graph_of(const std::shared_ptr<BoundGraph>& g, const std::shared_ptr<Scene>& scene) {
  const BoundGraph& b = need(g, "graph", "a csg.SceneGraph");
  const Scene& s = need(scene, "scene", "a csg.Scene");
  if (b.scene.get() != &s)
    throw Error(ErrorCode::usage, "", "graph",
        "was built from scene '" + (b.scene ? b.scene->id : std::string()) + "', not from scene '" + s.id +
            "'; a graph is used with the scene object it was built from (build_graph(scene))");
  return b.graph;
}

/// Error(parse) naming `field` for text that is not valid UTF-8 (bytes from Python), as the tools
/// refuse such a target with exit code 4.
const std::string& utf8(const std::string& text, const char* field) {
  std::size_t bad = 0;
  if (!io::is_valid_utf8(text, &bad))
    throw Error(ErrorCode::parse, "", field, "not valid UTF-8 at byte " + std::to_string(bad));
  return text;
}

/// C++ text as a Python str; bytes that are not UTF-8 (a file name on disk) become \xNN escapes
/// instead of raising UnicodeDecodeError, so that an error's message and fields always arrive.
py::str py_text(const std::string& s) {
  PyObject* o = PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "backslashreplace");
  if (!o) throw py::error_already_set();
  return py::reinterpret_steal<py::str>(o);
}

py::array_t<double> to_array(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

}  // namespace

PYBIND11_MODULE(_csg, m) {
  m.doc() = "libcsg: commonsense scene graphs for target localization and object search (C++ core)";
  m.attr("__version__") = CSG_VERSION_STRING;
  // Where the shipped files are in a share folder: the library's list (csg/shipped.hpp).
  py::dict files;
  files["model"] = shipped_files::kModel;
  files["model_nocs"] = shipped_files::kModelNocs;
  files["cooccurrence"] = shipped_files::kCooccurrence;
  files["vectors"] = shipped_files::kVectors;
  files["categories"] = shipped_files::kCategories;
  files["pairs"] = shipped_files::kPairs;
  m.attr("SHIPPED_FILES") = files;
  // The input formats, from the importer table (csg/io/importers.hpp), "auto" first.
  py::list formats;
  formats.append("auto");
  for (const io::Importer& i : io::importers()) formats.append(i.name);
  m.attr("INPUT_FORMATS") = formats;

  // csg::Error -> csg.Error with the code (the tools' exit code), its kind, the file and field.
  static py::exception<Error> error(m, "Error");
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object exc = py::handle(error.ptr())(py_text(e.what()));
      exc.attr("code") = static_cast<int>(e.code());
      exc.attr("kind") = to_string(e.code());
      exc.attr("file") = py_text(e.file());
      exc.attr("field") = py_text(e.field());
      exc.attr("problem") = py_text(e.problem());
      PyErr_SetObject(error.ptr(), exc.ptr());
    }
  });

  // --- scenes ---------------------------------------------------------------------------------
  py::class_<Room>(m, "Room")
      .def_readonly("id", &Room::id)
      .def_readonly("type", &Room::type)
      .def_property_readonly("polygon", [](const Room& r) {
        py::array_t<double> a({static_cast<py::ssize_t>(r.polygon.size()), py::ssize_t{2}});
        auto w = a.mutable_unchecked<2>();
        for (std::size_t i = 0; i < r.polygon.size(); ++i) {
          w(static_cast<py::ssize_t>(i), 0) = r.polygon[i].x();
          w(static_cast<py::ssize_t>(i), 1) = r.polygon[i].y();
        }
        return a;
      });
  py::class_<Object>(m, "Object")
      .def_readonly("id", &Object::id)
      .def_readonly("category", &Object::category)
      .def_property_readonly("center", [](const Object& o) { return Vec3(o.box.center); })
      .def_property_readonly("size", [](const Object& o) { return Vec3(o.box.size); })
      .def_readonly("yaw", &Object::yaw)
      .def_property_readonly("role", [](const Object& o) { return std::string(to_string(o.role)); })
      .def_readonly("parent", &Object::parent)
      .def_property_readonly("relation", [](const Object& o) { return std::string(to_string(o.relation)); })
      .def_readonly("room", &Object::room)
      .def_readonly("openable", &Object::openable)
      .def_readonly("is_open", &Object::is_open)
      .def_readonly("asset", &Object::asset)
      .def_readonly("asset_unknown", &Object::asset_unknown)
      .def_readonly("acceptable", &Object::acceptable)
      .def_readonly("known", &Object::known)
      .def("__repr__",
          [](const Object& o) { return "<csg.Object " + o.id + " (" + o.category + ", " + to_string(o.role) + ")>"; });
  py::class_<Scene, std::shared_ptr<Scene>>(m, "Scene")
      .def_readonly("id", &Scene::id)
      .def_readonly("source", &Scene::source)
      .def_readonly("rooms", &Scene::rooms)
      .def_readonly("objects", &Scene::objects)
      .def_property_readonly("robot",
          [](const Scene& s) -> std::optional<std::pair<Vec2, double>> {
            if (!s.robot) return std::nullopt;
            return std::make_pair(s.robot->position, s.robot->yaw);
          })
      .def(
          "to_json", [](const Scene& s, int indent) { return io::scene_to_json(s).dump(indent); },
          py::arg("indent") = -1, "The scene as csg-scene JSON text (docs/scene-format.md)")
      .def(
          "to_spark_dsg", [](const Scene& s, int indent) { return io::spark_dsg_to_json(s).dump(indent); },
          py::arg("indent") = -1, "The scene as a Spark-DSG JSON graph")
      .def("__repr__", [](const Scene& s) {
        return "<csg.Scene " + s.id + ": " + std::to_string(s.rooms.size()) + " rooms, " +
               std::to_string(s.objects.size()) + " objects>";
      });

  m.def(
      "_load_scenes",
      [](const std::string& path, const std::string& format, const std::string& asset_db,
          const std::string& ithor_rooms, const std::string& scannet_labels, const std::string& unknown_assets,
          const std::string& labels, const std::vector<std::string>& knowledge) {
        io::SceneLoader loader(
            load_options(format, asset_db, ithor_rooms, scannet_labels, unknown_assets, labels, knowledge));
        std::vector<std::shared_ptr<Scene>> out;
        for (Scene& s : loader.load(path)) out.push_back(std::make_shared<Scene>(std::move(s)));
        return out;
      },
      py::arg("path"), py::arg("format"), py::arg("asset_db"), py::arg("ithor_rooms"), py::arg("scannet_labels"),
      py::arg("unknown_assets"), py::arg("labels"), py::arg("knowledge"), py::call_guard<py::gil_scoped_release>());
  m.def(
      "_for_each_scene",
      [](const std::string& path, const std::function<void(std::shared_ptr<Scene>, std::size_t)>& f,
          const std::function<void(py::str, int, py::str, py::str, py::str)>& on_line_error, const std::string& format,
          const std::string& asset_db, const std::string& ithor_rooms, const std::string& scannet_labels,
          const std::string& unknown_assets, const std::string& labels, const std::vector<std::string>& knowledge) {
        if (!f) throw Error(ErrorCode::usage, "", "callback", "expected a callable, got None");
        io::SceneLoader loader(
            load_options(format, asset_db, ithor_rooms, scannet_labels, unknown_assets, labels, knowledge));
        std::size_t lines = 0;  // lines read (scenes and bad lines)
        std::function<void(const Error&)> line_error;
        if (on_line_error)
          line_error = [&](const Error& e) {
            ++lines;
            on_line_error(py_text(e.what()), static_cast<int>(e.code()), py_text(e.file()), py_text(e.field()),
                py_text(e.problem()));
          };
        try {
          loader.for_each(
              path,
              [&](Scene&& s, const io::SceneInfo& info) {
                ++lines;
                f(std::make_shared<Scene>(std::move(s)), info.line);
              },
              line_error);
        } catch (const Error& e) {
          // As the tools: an error of the whole file (a corrupt gzip member) after some lines were
          // read is one more failed part, passed to on_line_error; the scenes before it stay.
          if (!line_error || lines == 0 || e.code() == ErrorCode::usage || !io::is_json_lines_path(path)) throw;
          line_error(e);
        }
      },
      py::arg("path"), py::arg("callback"), py::arg("on_line_error"), py::arg("format"), py::arg("asset_db"),
      py::arg("ithor_rooms"), py::arg("scannet_labels"), py::arg("unknown_assets"), py::arg("labels"),
      py::arg("knowledge"));
  m.def(
      "scene_from_json",
      [](const std::string& text, const std::string& name) {
        return std::make_shared<Scene>(io::scene_from_json(io::parse_json(text, name), name));
      },
      py::arg("text"), py::arg("name") = "<string>", "A scene from csg-scene JSON text");
  m.def(
      "_save_scene",
      [](const std::shared_ptr<Scene>& scene, const std::string& path) {
        io::save_scene(need(scene, "scene", "a csg.Scene"), path);
      },
      py::arg("scene"), py::arg("path"));
  m.def(
      "_save_spark_dsg",
      [](const std::shared_ptr<Scene>& scene, const std::string& path) {
        io::save_spark_dsg(need(scene, "scene", "a csg.Scene"), path);
      },
      py::arg("scene"), py::arg("path"));

  // --- graphs (Eq. 1) --------------------------------------------------------------------------
  py::class_<BoundGraph, std::shared_ptr<BoundGraph>>(m, "SceneGraph")
      .def_property_readonly("num_nodes", [](const BoundGraph& b) { return b.graph.num_nodes(); })
      .def_property_readonly("num_edges", [](const BoundGraph& b) { return b.graph.num_edges(); })
      .def_property_readonly(
          "scene_id", [](const BoundGraph& b) { return b.scene ? b.scene->id : std::string(); },
          "id of the scene the graph was built from (the one scene it may be used with)")
      .def_property_readonly("node_ids",
          [](const BoundGraph& b) {
            const SceneGraph& g = b.graph;
            std::vector<std::string> ids;
            for (const GraphNode& n : g.nodes()) ids.push_back(n.id);
            return ids;
          })
      .def_property_readonly("node_objects",
          [](const BoundGraph& b) {
            const SceneGraph& g = b.graph;
            std::vector<std::size_t> idx;
            for (const GraphNode& n : g.nodes()) idx.push_back(n.object);
            return idx;
          })
      .def_property_readonly(
          "edge_index",
          [](const BoundGraph& b) {
            const SceneGraph& g = b.graph;
            py::array_t<std::int64_t> a({py::ssize_t{2}, static_cast<py::ssize_t>(g.num_edges())});
            auto w = a.mutable_unchecked<2>();
            for (std::size_t e = 0; e < g.num_edges(); ++e) {
              w(0, static_cast<py::ssize_t>(e)) = static_cast<std::int64_t>(g.edges()[e].src);
              w(1, static_cast<py::ssize_t>(e)) = static_cast<std::int64_t>(g.edges()[e].dst);
            }
            return a;
          },
          "(2, E) source / destination node indices, both directions of every Eq. 1 pair")
      .def_property_readonly("edge_distance",
          [](const BoundGraph& b) {
            const SceneGraph& g = b.graph;
            py::array_t<float> a(static_cast<py::ssize_t>(g.num_edges()));
            for (std::size_t e = 0; e < g.num_edges(); ++e) a.mutable_data()[e] = g.edges()[e].distance;
            return a;
          })
      .def_property_readonly(
          "edge_reasons",
          [](const BoundGraph& b) {
            const SceneGraph& g = b.graph;
            py::array_t<std::uint8_t> a(static_cast<py::ssize_t>(g.num_edges()));
            for (std::size_t e = 0; e < g.num_edges(); ++e) a.mutable_data()[e] = g.edges()[e].reasons;
            return a;
          },
          "bit set per edge: 1 distance, 2 receptacle, 4 nearest (Eq. 1 clauses)");
  m.def(
      "_build_graph",
      [](const std::shared_ptr<Scene>& scene, double d_thre, const std::string& metric, bool nearest) {
        const Scene& s = need(scene, "scene", "a csg.Scene");
        return std::make_shared<BoundGraph>(BoundGraph{scene, build_graph(s, edge_options(d_thre, metric, nearest))});
      },
      py::arg("scene"), py::arg("d_thre"), py::arg("metric"), py::arg("nearest"));
  m.def(
      "_graph_json",
      [](const std::shared_ptr<Scene>& scene, const std::shared_ptr<BoundGraph>& bound, double d_thre,
          const std::string& metric, bool nearest, int indent) {
        const SceneGraph& graph = graph_of(bound, scene);
        const EdgeRuleOptions e = edge_options(d_thre, metric, nearest);
        return io::graph_to_json(*scene, graph, ground_truth_all(*scene, graph, e), e).dump(indent);
      },
      py::arg("scene"), py::arg("graph"), py::arg("d_thre"), py::arg("metric"), py::arg("nearest"), py::arg("indent"));

  // --- scorers and the localizer ----------------------------------------------------------------
  py::class_<ItemScorer, ScorerPtr>(m, "Scorer")
      .def_property_readonly("name", &ItemScorer::name)
      .def(
          "score",
          [](const ItemScorer& s, const py::object& scene_arg, const py::object& graph_arg,
              const py::object& target_arg) {
            const auto scene = arg<Scene>(scene_arg, "scene", "a csg.Scene");
            const SceneGraph& g = graph_of(arg<BoundGraph>(graph_arg, "graph", "a csg.SceneGraph"), scene);
            const TargetQuery q = *arg<TargetQuery>(target_arg, "target", "a csg.TargetQuery (Localizer.resolve)");
            std::vector<double> p;
            {
              py::gil_scoped_release release;
              p = s.score(*scene, g, q);
            }
            return to_array(p);
          },
          py::arg("scene"), py::arg("graph"), py::arg("target"), "Eq. 2 link likelihood per graph node");
  m.def(
      "cooccurrence_scorer",
      [](const std::string& path, const std::string& unseen) -> ScorerPtr {
        model::Unseen u = model::Unseen::marginal;
        if (!model::parse_unseen(unseen, u))
          throw Error(ErrorCode::usage, "", "unseen", "expected marginal or zero, got '" + unseen + "'");
        return eval::StatisticalScorer::load(path, u);
      },
      py::arg("path"), py::arg("unseen") = "marginal",
      "The statistical baseline from a csg-cooccurrence (or receptacles) file, as csg-eval --cooccurrence");
  m.def(
      "receptacle_scorer",
      [](const std::string& path) -> ScorerPtr {
        return std::make_shared<eval::StatisticalScorer>(model::ReceptaclePrior::load(path));
      },
      py::arg("path"), "The receptacle prior of ProcTHOR's receptacles.json, as csg-eval --receptacles");

  py::class_<TargetQuery>(m, "TargetQuery")
      .def_readonly("request", &TargetQuery::request)
      .def_readonly("category", &TargetQuery::category)
      .def_readonly("known", &TargetQuery::known)
      .def_readonly("described", &TargetQuery::described)
      .def_readonly("name", &TargetQuery::name)
      .def_readonly("entry", &TargetQuery::entry)
      .def_property_readonly("relation", [](const TargetQuery& q) { return std::string(text::to_string(q.relation)); })
      .def_readonly("low_confidence", &TargetQuery::low_confidence)
      .def_readonly("confidence", &TargetQuery::confidence)
      .def_readonly("room_hints", &TargetQuery::room_hints)
      .def_property_readonly(
          "matched_by", [](const TargetQuery& q) { return std::string(text::to_string(q.matched_by)); })
      .def("as_dict", &query_dict);

  py::class_<Localized>(m, "Localization")
      .def_property_readonly("target", [](const Localized& l) { return query_dict(l.full.target); })
      .def_property_readonly(
          "likelihoods",
          [](const Localized& l) {
            std::vector<double> v(l.full.items.size());
            for (const ScoredItem& it : l.full.items) v[it.node] = it.likelihood;
            return to_array(v);
          },
          "likelihood per graph node (node order of build_graph), room hints applied")
      .def_property_readonly("node_ids",
          [](const Localized& l) {
            std::vector<std::string> ids;
            for (const GraphNode& n : l.session->scene().graph.nodes()) ids.push_back(n.id);
            return ids;
          })
      .def_property_readonly(
          "likelihood_map",
          [](const Localized& l) {
            const nav::LikelihoodMap& mp = l.full.localization.map;
            py::array_t<double> a({static_cast<py::ssize_t>(mp.height), static_cast<py::ssize_t>(mp.width)});
            std::copy(mp.values.begin(), mp.values.end(), a.mutable_data());
            return a;
          },
          "the Eq. 5 map, shape (height, width), row y = 0 at map_origin")
      .def_property_readonly("map_origin", [](const Localized& l) { return Vec2(l.full.localization.map.origin); })
      .def_property_readonly("map_cell_size", [](const Localized& l) { return l.full.localization.map.cell_size; })
      .def("to_json", &Localized::to_json, py::arg("indent") = -1,
          "the csg-localization document csg-localize prints (docs/localize-format.md)");

  py::class_<PyLocalizer, std::shared_ptr<PyLocalizer>>(m, "_Localizer")
      .def(py::init<const std::string&, const std::vector<std::string>&, const std::string&, const std::string&,
               const std::string&>(),
          py::arg("vectors"), py::arg("knowledge"), py::arg("model"), py::arg("wordnet"), py::arg("name"),
          py::call_guard<py::gil_scoped_release>())
      .def_property_readonly("scorer", &PyLocalizer::scorer)
      .def(
          "resolve",
          [](const PyLocalizer& l, const std::string& request) {
            return resolve_target(utf8(request, "request"), *l.knowledge().resolver);
          },
          py::arg("request"), "a category or free-form request -> the target the model sees (the one resolver)")
      .def(
          "category_target",
          [](const PyLocalizer& l, const std::string& category) {
            return category_target(utf8(category, "category"), *l.knowledge().resolver);
          },
          py::arg("category"))
      .def(
          "_localize",
          [](const PyLocalizer& l, std::shared_ptr<Scene> scene, const TargetQuery& q, std::optional<Vec2> robot,
              const std::string& preset, double radius, double room_hint_factor, std::size_t top,
              const std::vector<std::string>& known, bool known_all) {
            need(scene, "scene", "a csg.Scene");
            if (robot && !robot->allFinite())
              throw Error(ErrorCode::usage, "", "robot", "expected finite x, y in metres");
            Localized out;
            out.scene = scene;
            out.top = top;
            out.opts.params.radius = radius;
            out.opts.room_hint_factor = room_hint_factor;
            // csg-localize's rules, from the library: the preset for the scene, the ranges checked.
            out.opts.params.hyper = preset_for(preset, *scene, "preset");
            check_localize_options(out.opts, "radius", "room_hint_factor");
            out.opts.top_items = 0;
            out.opts.top_regions = 0;
            if (!known.empty() || known_all) {
              // Known movable objects join the graph (docs/method.md §1.1); the caller's scene stays as it is.
              auto copy = std::make_shared<Scene>(*scene);
              mark_known(*copy, known, known_all, scene->id, "known");
              out.scene = copy;
            }
            auto session = std::make_shared<csg::Localizer>(l.localizer().fork());
            session->options() = out.opts;
            if (!std::any_of(out.scene->objects.begin(), out.scene->objects.end(),
                    [](const Object& o) { return o.role == Role::stationary; }))
              throw Error(ErrorCode::invalid, scene->id, "objects", "the scene has no stationary item to search near");
            session->prepare(*out.scene);
            if (session->scene().graph.num_nodes() == 0)
              throw Error(ErrorCode::invalid, scene->id, "objects", "the scene has no stationary item to search near");
            out.full = session->localize(q, robot);
            out.session = std::move(session);
            return out;
          },
          py::arg("scene"), py::arg("target"), py::arg("robot"), py::arg("preset"), py::arg("radius"),
          py::arg("room_hint_factor"), py::arg("top"), py::arg("known"), py::arg("known_all"),
          py::call_guard<py::gil_scoped_release>());

  // --- link evaluation (csg-eval links) -----------------------------------------------------------
  m.def(
      "_evaluate_links",
      [](const std::vector<std::pair<std::string, std::vector<std::shared_ptr<Scene>>>>& sets,
          const std::vector<ScorerPtr>& scorers, std::shared_ptr<PyLocalizer> knowledge, double d_thre,
          const std::string& metric, bool nearest, double threshold, unsigned threads,
          const std::vector<double>& known_fractions, std::uint64_t known_seed) {
        if (!(threshold > 0.0 && threshold <= 1.0)) throw Error(ErrorCode::usage, "", "threshold", "must be in (0, 1]");
        std::vector<eval::LinkDataset> datasets;
        for (const auto& [name, scenes] : sets) {
          eval::LinkDataset ds;
          ds.name = utf8(name, "datasets");
          for (std::size_t k = 0; k < scenes.size(); ++k) {
            const std::string field = "datasets['" + io::to_valid_utf8(name) + "'][" + std::to_string(k) + "]";
            if (!scenes[k]) throw Error(ErrorCode::usage, "", field, "expected a csg.Scene, got None");
            ds.scenes.push_back(*scenes[k]);
          }
          datasets.push_back(std::move(ds));
        }
        for (std::size_t k = 0; k < scorers.size(); ++k)
          if (!scorers[k])
            throw Error(ErrorCode::usage, "", "scorers[" + std::to_string(k) + "]", "expected a csg.Scorer, got None");
        eval::LinkEvalOptions opts;
        opts.edges = edge_options(d_thre, metric, nearest);
        opts.threshold = threshold;
        opts.threads = threads;
        opts.known_fractions = known_fractions;
        opts.known_seed = known_seed;
        // As csg-eval: with a knowledge base the targets go through the resolver, else plain names.
        if (knowledge) {
          std::shared_ptr<const text::KnowledgeBundle> kb = knowledge->knowledge_ptr();
          opts.query = [kb](const Scene&, const Object& o) { return category_target(o.category, *kb->resolver); };
        }
        std::vector<const ItemScorer*> raw;
        for (const auto& s : scorers) raw.push_back(s.get());
        const eval::LinkEvaluation ev = eval::evaluate_links(datasets, raw, opts);
        return std::make_pair(ev.to_json().dump(1), ev.to_markdown());
      },
      py::arg("datasets"), py::arg("scorers"), py::arg("knowledge"), py::arg("d_thre"), py::arg("metric"),
      py::arg("nearest"), py::arg("threshold"), py::arg("threads"), py::arg("known_fractions"), py::arg("known_seed"),
      py::call_guard<py::gil_scoped_release>());

  // --- the search simulator (csg-search) ----------------------------------------------------------
  m.def(
      "_search_scene",
      [](const std::shared_ptr<Scene>& scene_ptr, const std::vector<std::pair<std::string, ScorerPtr>>& policies,
          std::shared_ptr<PyLocalizer> knowledge, int per_scene, std::uint64_t seed, int max_steps, int max_steps_house,
          double radius, double miss, double visibility, double cell) {
        const Scene& scene = need(scene_ptr, "scene", "a csg.Scene");
        if (policies.empty()) throw Error(ErrorCode::usage, "", "policies", "no policy given");
        if (per_scene < 1 || per_scene > 100000)
          throw Error(ErrorCode::usage, "", "episodes_per_scene", "must be in 1..100000");
        if (max_steps < 1 || max_steps_house < 1) throw Error(ErrorCode::usage, "", "max_steps", "must be positive");
        if (!(radius > 0.0 && radius < 100.0)) throw Error(ErrorCode::usage, "", "radius", "must be in (0, 100) m");
        if (!(miss >= 0.0 && miss <= 1.0)) throw Error(ErrorCode::usage, "", "miss_prob", "must be in [0, 1]");
        if (!(visibility > 0.0 && visibility < 100.0))
          throw Error(ErrorCode::usage, "", "visibility", "must be in (0, 100) m");
        if (!(cell >= 0.01 && cell <= 0.25))
          throw Error(ErrorCode::usage, "", "cell_size", "must be in [0.01, 0.25] m");
        std::vector<search::PolicyKind> kinds;
        search::PolicyScorers scorers;
        for (const auto& [name, scorer] : policies) {
          const auto kind = search::parse_policy_kind(name);
          if (!kind) throw Error(ErrorCode::usage, "", "policies", "unknown policy '" + name + "'");
          kinds.push_back(*kind);
          if (!search::uses_scorer(*kind)) continue;
          std::shared_ptr<const ItemScorer>& slot = *kind == search::PolicyKind::csg_os        ? scorers.csg_os
                                                    : *kind == search::PolicyKind::csg_os_nocs ? scorers.csg_os_nocs
                                                                                               : scorers.statistical;
          slot = scorer;
        }
        search::RunOptions o;
        o.per_scene = per_scene;
        o.seed = seed;
        o.max_steps = max_steps;
        o.max_steps_house = max_steps_house;
        o.radius = radius;
        o.miss_probability = miss;
        o.visibility = visibility;
        o.cell_size = cell;
        const search::SceneRun run = search::run_scene_episodes(
            scene, kinds, scorers, knowledge ? knowledge->knowledge().resolver.get() : nullptr, o, {}, scene.id);
        std::vector<std::string> lines;
        std::istringstream in(run.jsonl);
        for (std::string line; std::getline(in, line);)
          if (!line.empty()) lines.push_back(std::move(line));
        return lines;
      },
      py::arg("scene"), py::arg("policies"), py::arg("knowledge"), py::arg("episodes_per_scene"), py::arg("seed"),
      py::arg("max_steps"), py::arg("max_steps_house"), py::arg("radius"), py::arg("miss_prob"), py::arg("visibility"),
      py::arg("cell_size"), py::call_guard<py::gil_scoped_release>());
}
