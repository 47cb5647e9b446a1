// VRML 2.0 (VRML97): the IndexedFaceSets of the scene graph, in world coordinates. Written by
// hand (no maintained library reads VRML to a plain mesh): the file is parsed into a small
// tree of the nodes that matter (Transform and the grouping nodes, Shape, IndexedFaceSet,
// Coordinate), USE sharing the DEF's node, then walked with the transforms composed. Every
// other node and field is skipped by balanced brackets, so unknown content is harmless.
#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "io/internal/soup_readers.h"
#include "io/internal/text_scan.h"

namespace shellforge::soup_readers {
namespace {

using text_scan::Places;

// Nodes nested deeper than this (counting what USE brings in) are refused: the parse and the
// walk recurse once per level.
constexpr int kMaxDepth = 500;
// Points plus corners the walk may emit beyond the file's size in bytes (which bounds what the
// file writes out itself): USE can copy a shape exponentially often.
constexpr uint64_t kMaxExpansion = 50'000'000;

// Tokens of the VRML classic encoding: { } [ ] as tokens of their own, strings in double quotes
// (with \" and \\), commas blank, '#' to the end of the line a comment.
class VrmlTokens {
public:
    VrmlTokens(const Places& places, std::string_view text)
        : places_(places), p_(text.data()), end_(text.data() + text.size()) {}

    std::string_view next() {
        if (peeked_) {
            peeked_ = false;
            tokenLine_ = peekLine_;
            return peek_;
        }
        return scan(tokenLine_);
    }

    std::string_view peek() {
        if (!peeked_) {
            peek_ = scan(peekLine_);
            peeked_ = true;
        }
        return peek_;
    }

    long line() const { return tokenLine_; }

    [[noreturn]] void fail(const std::string& what) const {
        throw MeshIoError(places_.line(tokenLine_, what));
    }
    [[noreturn]] void failAt(long line, const std::string& what) const {
        throw MeshIoError(places_.line(line, what));
    }

    static std::string describe(std::string_view token) {
        return token.empty() ? "the end of the file" : text_scan::show(token);
    }

private:
    std::string_view scan(long& line) {
        for (;;) {
            while (p_ < end_ && (text_scan::Lexer::isSpace(*p_) || *p_ == ',')) {
                if (*p_ == '\n') ++line_;
                ++p_;
            }
            if (p_ < end_ && *p_ == '#') {
                while (p_ < end_ && *p_ != '\n') ++p_;
                continue;
            }
            break;
        }
        line = line_;
        if (p_ >= end_) return {};
        const char* start = p_;
        if (*p_ == '{' || *p_ == '}' || *p_ == '[' || *p_ == ']') {
            ++p_;
        } else if (*p_ == '"') {
            for (++p_; p_ < end_ && *p_ != '"'; ++p_) {
                if (*p_ == '\\' && p_ + 1 < end_) ++p_;
                if (*p_ == '\n') ++line_;
            }
            if (p_ >= end_) failAt(line, "unterminated string");
            ++p_;
        } else {
            while (p_ < end_ && !text_scan::Lexer::isSpace(*p_) && *p_ != ',' && *p_ != '#' &&
                   *p_ != '{' && *p_ != '}' && *p_ != '[' && *p_ != ']' && *p_ != '"')
                ++p_;
        }
        return {start, static_cast<size_t>(p_ - start)};
    }

    const Places& places_;
    const char* p_;
    const char* end_;
    long line_ = 1;
    long tokenLine_ = 1;
    std::string_view peek_;
    bool peeked_ = false;
    long peekLine_ = 1;
};

struct VrmlNode {
    enum class Kind { Transform, Group, Shape, FaceSet, Coordinate, Other };
    Kind kind = Kind::Other;
    long line = 0;
    int depth = 1;                                          // levels below and including this one
    Eigen::Affine3d local = Eigen::Affine3d::Identity();    // Transform
    std::vector<std::shared_ptr<const VrmlNode>> children;  // grouping; Shape: its geometry
    int visibleChild = -1;                                  // Switch, LOD: only this child; -1 all
    bool showNone = false;                                  // Switch with whichChoice -1
    std::shared_ptr<const VrmlNode> coord;                  // IndexedFaceSet
    std::vector<int> coordIndex;                            // IndexedFaceSet, -1 ends a face
    std::vector<long> indexLine;                            // the line of each coordIndex entry
    std::vector<Vec3> points;                               // Coordinate
};
using NodePtr = std::shared_ptr<const VrmlNode>;

bool isNumberStart(std::string_view t) {
    return !t.empty() &&
           ((t[0] >= '0' && t[0] <= '9') || t[0] == '-' || t[0] == '+' || t[0] == '.');
}

bool isBracket(std::string_view t) { return t == "{" || t == "}" || t == "[" || t == "]"; }

class VrmlParser {
public:
    VrmlParser(const Places& places, std::string_view text) : tokens_(places, text) {}

    // The top-level nodes of the file.
    std::vector<NodePtr> parseFile() {
        std::vector<NodePtr> roots;
        while (!tokens_.peek().empty()) {
            if (NodePtr node = statement(0)) roots.push_back(node);
        }
        return roots;
    }

private:
    // A node, DEF name node, USE name, or a PROTO, EXTERNPROTO or ROUTE (which give no node).
    NodePtr statement(int depth) {
        std::string_view token = tokens_.next();
        if (token == "DEF") {
            std::string name(tokens_.next());
            if (name.empty() || isBracket(name)) tokens_.fail("expected a name after DEF");
            NodePtr node = nodeOfType(tokens_.next(), depth);
            defs_[name] = node;  // after its body: a node cannot USE itself
            return node;
        }
        if (token == "USE") {
            std::string_view name = tokens_.next();
            auto it = defs_.find(std::string(name));
            if (it == defs_.end())
                tokens_.fail("USE " + VrmlTokens::describe(name) + " names no DEF before it");
            return it->second;
        }
        if (token == "PROTO") {
            tokens_.next();
            skipBracketed("[");
            skipBracketed("{");
            return nullptr;
        }
        if (token == "EXTERNPROTO") {
            tokens_.next();
            skipBracketed("[");
            skipValue(depth);  // the URL or URLs
            return nullptr;
        }
        if (token == "ROUTE") {
            for (int k = 0; k < 3; ++k) tokens_.next();
            return nullptr;
        }
        if (token == "NULL") return nullptr;
        return nodeOfType(token, depth);
    }

    NodePtr nodeOfType(std::string_view type, int depth) {
        if (type.empty() || isBracket(type) || type[0] == '"' || isNumberStart(type))
            tokens_.fail("expected a node type, found " + VrmlTokens::describe(type));
        if (depth > kMaxDepth)
            tokens_.fail("nodes nested more than " + std::to_string(kMaxDepth) + " deep");
        auto node = std::make_shared<VrmlNode>();
        node->line = tokens_.line();
        if (tokens_.next() != "{") tokens_.fail("expected \"{\" after " + std::string(type));
        const long open = tokens_.line();
        if (type == "Transform" || type == "Group" || type == "Anchor" || type == "Billboard" ||
            type == "Collision" || type == "Switch" || type == "LOD") {
            node->kind = type == "Transform" ? VrmlNode::Kind::Transform : VrmlNode::Kind::Group;
            if (type == "LOD") node->visibleChild = 0;  // the most detailed level
            if (type == "Switch") node->showNone = true;
        } else if (type == "Shape") {
            node->kind = VrmlNode::Kind::Shape;
        } else if (type == "IndexedFaceSet") {
            node->kind = VrmlNode::Kind::FaceSet;
        } else if (type == "Coordinate") {
            node->kind = VrmlNode::Kind::Coordinate;
        } else {
            skipUntilClose("{", open);
            return node;
        }
        fields(*node, open, depth);
        for (const NodePtr& child : node->children)
            node->depth = std::max(node->depth, child->depth + 1);
        if (node->coord) node->depth = std::max(node->depth, node->coord->depth + 1);
        if (node->depth > kMaxDepth)
            tokens_.fail("nodes nested (with USE) more than " + std::to_string(kMaxDepth) +
                         " deep");
        return node;
    }

    // The fields of a node this reader understands, up to its closing brace.
    void fields(VrmlNode& node, long open, int depth) {
        std::string_view pending;  // a field name skipValue read while looking for a value
        for (;;) {
            std::string_view field = pending.empty() ? tokens_.next() : pending;
            pending = {};
            if (field == "}") return;
            if (field.empty()) tokens_.failAt(open, "unterminated \"{\" (the file ends inside it)");
            if (isBracket(field))
                tokens_.fail("expected a field name, found " + VrmlTokens::describe(field));
            if (!readField(node, field, depth)) pending = skipValue(depth);
        }
    }

    // Reads `field` of `node` if it is one that matters; false to skip its value.
    bool readField(VrmlNode& node, std::string_view field, int depth) {
        using Kind = VrmlNode::Kind;
        if (tokens_.peek() == "IS") return false;  // inside a PROTO body
        const bool grouping = node.kind == Kind::Transform || node.kind == Kind::Group;
        if (grouping && (field == "children" || field == "choice" || field == "level")) {
            nodeList(node.children, depth);
        } else if (node.kind == Kind::Group && field == "whichChoice") {
            node.visibleChild = static_cast<int>(integer("whichChoice"));
            node.showNone = node.visibleChild < 0;
        } else if (node.kind == Kind::Transform && transformField(node, field)) {
        } else if (node.kind == Kind::Shape && field == "geometry") {
            if (NodePtr geometry = statement(depth + 1)) node.children = {geometry};
        } else if (node.kind == Kind::FaceSet && field == "coord") {
            node.coord = statement(depth + 1);
            if (node.coord && node.coord->kind != Kind::Coordinate)
                tokens_.fail("the coord of an IndexedFaceSet must be a Coordinate node");
        } else if (node.kind == Kind::FaceSet && field == "coordIndex") {
            indexList(node);
        } else if (node.kind == Kind::Coordinate && field == "point") {
            pointList(node.points);
        } else {
            return false;
        }
        return true;
    }

    // The composed matrix of Transform: T * C * R * SR * S * -SR * -C (VRML97 6.52).
    bool transformField(VrmlNode& node, std::string_view field) {
        auto& t = transform_[&node];
        if (field == "translation")
            t.translation = vec3("translation");
        else if (field == "center")
            t.center = vec3("center");
        else if (field == "scale")
            t.scale = vec3("scale");
        else if (field == "rotation")
            t.rotation = rotation("rotation");
        else if (field == "scaleOrientation")
            t.scaleOrientation = rotation("scaleOrientation");
        else
            return false;
        node.local = Eigen::Translation3d(t.translation) * Eigen::Translation3d(t.center) *
                     t.rotation * t.scaleOrientation * Eigen::Scaling(t.scale) *
                     t.scaleOrientation.inverse() * Eigen::Translation3d(-t.center);
        return true;
    }

    double number(std::string_view what) {
        std::string_view token = tokens_.next();
        double value;
        const text_scan::NumberRead read = text_scan::readNumber(token, value);
        if (read == text_scan::NumberRead::NotFinite)
            tokens_.fail(std::string(what) + " " + text_scan::show(token) +
                         " is not a finite number");
        if (read != text_scan::NumberRead::Ok)
            tokens_.fail("expected " + std::string(what) + ", found " +
                         VrmlTokens::describe(token));
        return value;
    }

    long long integer(std::string_view what) {
        std::string_view token = tokens_.next();
        long long value;
        if (!text_scan::parseInt(token, value))
            tokens_.fail("expected an integer " + std::string(what) + ", found " +
                         VrmlTokens::describe(token));
        return value;
    }

    Vec3 vec3(std::string_view what) {
        Vec3 v;
        for (int k = 0; k < 3; ++k) v[k] = number(what);
        return v;
    }

    Eigen::AngleAxisd rotation(std::string_view what) {
        Vec3 axis = vec3(what);
        const double angle = number(what);
        // A zero axis (written by some exporters for "no rotation") has no direction to turn about.
        if (axis.norm() == 0) return Eigen::AngleAxisd(0, Vec3::UnitZ());
        return Eigen::AngleAxisd(angle, axis.normalized());
    }

    // An MFNode value: [ statements ] or a single statement.
    void nodeList(std::vector<NodePtr>& out, int depth) {
        if (tokens_.peek() != "[") {
            if (NodePtr node = statement(depth + 1)) out.push_back(node);
            return;
        }
        tokens_.next();
        const long open = tokens_.line();
        while (tokens_.peek() != "]") {
            if (tokens_.peek().empty())
                tokens_.failAt(open, "unterminated \"[\" (the file ends inside it)");
            if (NodePtr node = statement(depth + 1)) out.push_back(node);
        }
        tokens_.next();
    }

    void pointList(std::vector<Vec3>& out) {
        const bool bracketed = tokens_.peek() == "[";
        if (!bracketed) {
            out.push_back(vec3("a point coordinate"));
            return;
        }
        tokens_.next();
        const long open = tokens_.line();
        while (tokens_.peek() != "]") {
            if (tokens_.peek().empty())
                tokens_.failAt(open, "unterminated \"[\" (the file ends inside it)");
            if (out.size() >= kMaxIndex) tokens_.fail("too many points");
            out.push_back(vec3("a point coordinate"));
        }
        tokens_.next();
    }

    void indexList(VrmlNode& node) {
        const bool bracketed = tokens_.peek() == "[";
        if (bracketed) tokens_.next();
        const long open = tokens_.line();
        while (!bracketed || tokens_.peek() != "]") {
            if (tokens_.peek().empty())
                tokens_.failAt(open, "unterminated \"[\" (the file ends inside it)");
            const long long index = integer("coordIndex entry");
            if (index < -1 || index > static_cast<long long>(kMaxIndex))
                tokens_.fail("coordIndex entry " + std::to_string(index) +
                             " (-1 or a point index expected)");
            node.coordIndex.push_back(static_cast<int>(index));
            node.indexLine.push_back(tokens_.line());
            if (!bracketed) return;
        }
        tokens_.next();
    }

    // A field value of a type this reader does not read. Returns the next field's name when
    // it had to read it to see that this value is over (an identifier not followed by "{").
    std::string_view skipValue(int depth) {
        std::string_view token = tokens_.peek();
        if (token == "[" || token == "{") {
            tokens_.next();
            skipUntilClose(token, tokens_.line());
        } else if (!token.empty() && token[0] == '"') {
            tokens_.next();
        } else if (token == "TRUE" || token == "FALSE" || token == "NULL") {
            tokens_.next();
        } else if (token == "IS" || token == "USE") {
            tokens_.next();
            tokens_.next();
        } else if (token == "DEF") {
            statement(depth + 1);
        } else if (isNumberStart(token)) {
            while (isNumberStart(tokens_.peek())) tokens_.next();
        } else if (!token.empty() && !isBracket(token)) {
            tokens_.next();
            if (tokens_.peek() != "{") return token;
            tokens_.next();
            skipUntilClose("{", tokens_.line());  // an SFNode value of a node type not read
        }
        return {};
    }

    void skipBracketed(std::string_view open) {
        if (tokens_.next() != open) tokens_.fail("expected \"" + std::string(open) + "\"");
        skipUntilClose(open, tokens_.line());
    }

    // Skips to the bracket that closes `open` (already read at `line`), nested ones matched.
    void skipUntilClose(std::string_view open, long line) {
        std::vector<char> stack{open[0]};
        std::vector<long> lines{line};
        while (!stack.empty()) {
            std::string_view token = tokens_.next();
            if (token.empty())
                tokens_.failAt(lines.back(), "unterminated \"" + std::string(1, stack.back()) +
                                                 "\" (the file ends inside it)");
            if (token == "{" || token == "[") {
                stack.push_back(token[0]);
                lines.push_back(tokens_.line());
            } else if (token == "}" || token == "]") {
                if ((token == "}") != (stack.back() == '{'))
                    tokens_.fail("\"" + std::string(token) + "\" closes the \"" +
                                 std::string(1, stack.back()) + "\" of line " +
                                 std::to_string(lines.back()));
                stack.pop_back();
                lines.pop_back();
            }
        }
    }

    struct TransformFields {
        Vec3 translation = Vec3::Zero();
        Vec3 center = Vec3::Zero();
        Vec3 scale = Vec3::Ones();
        Eigen::AngleAxisd rotation{0, Vec3::UnitZ()};
        Eigen::AngleAxisd scaleOrientation{0, Vec3::UnitZ()};
    };

    VrmlTokens tokens_;
    std::unordered_map<std::string, NodePtr> defs_;
    std::unordered_map<const VrmlNode*, TransformFields> transform_;
};

// The walk: every IndexedFaceSet once per path to it, its points through the composed matrix.
class SceneWalk {
public:
    SceneWalk(const Places& places, PolygonSoup& soup, uint64_t limit)
        : places_(places), soup_(soup), limit_(limit) {}

    void walk(const NodePtr& node, const Eigen::Affine3d& toWorld) {
        using Kind = VrmlNode::Kind;
        if (node->kind == Kind::FaceSet) return faceSet(*node, toWorld);
        if (node->kind == Kind::Shape || node->kind == Kind::Group) {
            if (node->showNone) return;
            for (size_t k = 0; k < node->children.size(); ++k) {
                if (node->visibleChild < 0 || static_cast<size_t>(node->visibleChild) == k)
                    walk(node->children[k], toWorld);
            }
        }
        if (node->kind == Kind::Transform) {
            const Eigen::Affine3d inner = toWorld * node->local;
            for (const NodePtr& child : node->children) walk(child, inner);
        }
    }

    // What the walk would emit, with every USE counted: refused before it runs out of memory.
    uint64_t cost(const NodePtr& node) {
        auto [it, inserted] = cost_.try_emplace(node.get(), 0);
        if (!inserted) return it->second;
        uint64_t total =
            node->kind == VrmlNode::Kind::FaceSet
                ? node->coordIndex.size() + (node->coord ? node->coord->points.size() : 0)
                : 0;
        for (const NodePtr& child : node->children)
            total = std::min(total + cost(child), limit_ + 1);
        cost_[node.get()] = total;
        return total;
    }

private:
    void faceSet(const VrmlNode& node, const Eigen::Affine3d& toWorld) {
        if (node.coordIndex.empty()) return;
        if (!node.coord)
            throw MeshIoError(
                places_.line(node.line, "an IndexedFaceSet with coordIndex but no coord"));
        const size_t base = soup_.points.size();
        const std::vector<Vec3>& points = node.coord->points;
        for (const Vec3& p : points) soup_.points.push_back(toWorld * p);
        size_t start = 0;
        for (size_t k = 0; k <= node.coordIndex.size(); ++k) {
            if (k < node.coordIndex.size() && node.coordIndex[k] >= 0) {
                if (static_cast<size_t>(node.coordIndex[k]) >= points.size()) {
                    throw MeshIoError(places_.line(
                        node.indexLine[k], "coordIndex " + std::to_string(node.coordIndex[k]) +
                                               " is out of range (the Coordinate of line " +
                                               std::to_string(node.coord->line) + " has " +
                                               std::to_string(points.size()) + " points)"));
                }
                soup_.corners.push_back(
                    static_cast<int>(base + static_cast<size_t>(node.coordIndex[k])));
                continue;
            }
            const size_t corners = k - start;
            if (corners > 0 && corners < 3)
                throw MeshIoError(places_.line(
                    node.indexLine[start],
                    "a face of " + std::to_string(corners) + " corners (3 or more expected)"));
            if (corners > 0) closePolygon(places_, soup_, node.indexLine[start]);
            start = k + 1;
        }
    }

    const Places& places_;
    PolygonSoup& soup_;
    uint64_t limit_;
    std::unordered_map<const VrmlNode*, uint64_t> cost_;
};

void checkHeader(const Places& places, std::string_view text) {
    const std::string_view first = text.substr(0, text.find('\n'));
    if (first.substr(0, 10) == "#VRML V2.0") return;
    if (first.substr(0, 10) == "#VRML V1.0")
        throw MeshIoError(
            places.line(1, "VRML 1.0 is not supported (only VRML 2.0, \"#VRML V2.0 utf8\")"));
    throw MeshIoError(places.line(1, "expected the header \"#VRML V2.0 utf8\", found " +
                                         text_scan::show(first.substr(0, 40))));
}

}  // namespace

PolygonSoup readVrml(const Places& places, std::string_view text) {
    checkHeader(places, text);
    VrmlParser parser(places, text);
    const std::vector<NodePtr> roots = parser.parseFile();
    PolygonSoup soup;
    soup.format = "VRML 2.0";
    const uint64_t limit = kMaxExpansion + text.size();
    SceneWalk walk(places, soup, limit);
    uint64_t total = 0;
    for (const NodePtr& root : roots) total = std::min(total + walk.cost(root), limit + 1);
    if (total > limit) {
        throw MeshIoError(places.file("the scene, with every USE copied, would have more than " +
                                      std::to_string(limit) + " points and corners"));
    }
    for (const NodePtr& root : roots) walk.walk(root, Eigen::Affine3d::Identity());
    return soup;
}

}  // namespace shellforge::soup_readers
