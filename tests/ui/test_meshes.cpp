// Mesh loading: every format, orientation and scale, the cache, background loading and stand-ins
// for meshes that are missing or unreadable.

#include "testsupport.hpp"

#include <marionette/render/meshcache.hpp>
#include <marionette/render/robotvisuals.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

#include <thread>

using namespace marionette;
using namespace marionette::render;

class TestMeshes : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void formats_data();
    void formats();
    void outwardNormals_data();
    void outwardNormals();
    void objAndDaeColours();
    void unreadableFileIsAnError();
    void cacheLoadsEachFileOnce();
    void backgroundJobReportsProgress();
    void robotVisualsFromUrdf();
    void mirroredPartIsFlagged();
    void missingMeshesGetStandIns();
};

namespace {

Eigen::Vector3f extent(const CpuMesh& mesh) { return mesh.boundsMax - mesh.boundsMin; }

std::shared_ptr<const RobotVisuals> visualsOf(const char* urdf, MeshCache& cache, std::vector<Warning>* urdfWarnings = nullptr)
{
    auto loaded = loadUrdfFile(test::testDataPath(urdf));
    if (!loaded) {
        qWarning("%s", loaded.error().message().c_str());
        return nullptr;
    }
    if (urdfWarnings)
        *urdfWarnings = loaded->warnings;
    return buildRobotVisuals(loaded->model, cache);
}

} // namespace

void TestMeshes::formats_data()
{
    QTest::addColumn<QString>("file");
    QTest::addColumn<int>("triangles");
    QTest::addColumn<QList<double>>("size"); // bounds extent x, y, z in the file's units, z up after loading
    QTest::newRow("binary STL") << "meshes/box_binary.stl" << 12 << QList<double>{0.1, 0.1, 0.1};
    QTest::newRow("ASCII STL, upper-case .STL") << "meshes/box_ascii.STL" << 12 << QList<double>{0.2, 0.1, 0.05};
    QTest::newRow("millimetre STL") << "meshes/box_mm.stl" << 12 << QList<double>{100, 100, 100};
    QTest::newRow("OBJ") << "meshes/box.obj" << 12 << QList<double>{0.1, 0.1, 0.1};
    QTest::newRow("DAE Z_UP") << "meshes/tall_zup.dae" << 12 << QList<double>{0.1, 0.1, 0.3};
    QTest::newRow("DAE Y_UP stands up along z") << "meshes/tall_yup.dae" << 12 << QList<double>{0.1, 0.1, 0.3};
}

void TestMeshes::formats()
{
    QFETCH(QString, file);
    QFETCH(int, triangles);
    QFETCH(QList<double>, size);
    const MeshLoadResult loaded = loadMeshFile(test::testDataPath(file.toUtf8().constData()));
    QVERIFY2(loaded.mesh, loaded.error.c_str());
    QCOMPARE(int(loaded.mesh->triangleCount()), triangles);
    QCOMPARE(loaded.mesh->normals.size(), loaded.mesh->positions.size());
    const Eigen::Vector3f e = extent(*loaded.mesh);
    const double tolerance = 1e-4 * size[0];
    QVERIFY2(std::abs(e.x() - size[0]) < tolerance && std::abs(e.y() - size[1]) < tolerance
                 && std::abs(e.z() - size[2]) < tolerance,
             qPrintable(QStringLiteral("extent %1 %2 %3").arg(e.x()).arg(e.y()).arg(e.z())));
    QVERIFY(loaded.mesh->bvh);
}

void TestMeshes::outwardNormals_data()
{
    QTest::addColumn<QString>("file");
    QTest::newRow("binary STL") << "meshes/box_binary.stl";
    QTest::newRow("ASCII STL") << "meshes/box_ascii.STL";
    QTest::newRow("OBJ") << "meshes/box.obj";
    QTest::newRow("DAE Z_UP") << "meshes/tall_zup.dae";
    QTest::newRow("DAE Y_UP") << "meshes/tall_yup.dae";
}

void TestMeshes::outwardNormals()
{
    // on a box every vertex normal points away from the centre, and triangles wind with it
    QFETCH(QString, file);
    const MeshLoadResult loaded = loadMeshFile(test::testDataPath(file.toUtf8().constData()));
    QVERIFY2(loaded.mesh, loaded.error.c_str());
    const CpuMesh& mesh = *loaded.mesh;
    const Eigen::Vector3f center = (mesh.boundsMin + mesh.boundsMax) / 2;
    for (std::size_t v = 0; v < mesh.positions.size(); ++v)
        QVERIFY(mesh.normals[v].dot(mesh.positions[v] - center) > 0);
    for (std::size_t t = 0; t < mesh.triangleCount(); ++t) {
        const Eigen::Vector3f& a = mesh.positions[mesh.indices[3 * t]];
        const Eigen::Vector3f& b = mesh.positions[mesh.indices[3 * t + 1]];
        const Eigen::Vector3f& c = mesh.positions[mesh.indices[3 * t + 2]];
        QVERIFY((b - a).cross(c - a).dot((a + b + c) / 3 - center) > 0);
    }
}

void TestMeshes::objAndDaeColours()
{
    const MeshLoadResult obj = loadMeshFile(test::testDataPath("meshes/box.obj"));
    QVERIFY2(obj.mesh, obj.error.c_str());
    QCOMPARE(obj.mesh->subMeshes.size(), std::size_t(1));
    QVERIFY(obj.mesh->subMeshes[0].hasColor);
    QVERIFY(obj.mesh->subMeshes[0].color.head<3>().isApprox(Eigen::Vector3f(0.8f, 0.1f, 0.1f), 1e-3f));

    const MeshLoadResult dae = loadMeshFile(test::testDataPath("meshes/tall_zup.dae"));
    QVERIFY2(dae.mesh, dae.error.c_str());
    QVERIFY(dae.mesh->subMeshes[0].hasColor);
    QVERIFY(dae.mesh->subMeshes[0].color.isApprox(Eigen::Vector4f(0.1f, 0.7f, 0.2f, 1.0f), 1e-3f));

    // STL has no materials: the URDF colour decides
    const MeshLoadResult stl = loadMeshFile(test::testDataPath("meshes/box_binary.stl"));
    QVERIFY(!stl.mesh->subMeshes[0].hasColor);
}

void TestMeshes::unreadableFileIsAnError()
{
    for (const char* file : {"meshes/not_a_mesh.stl", "meshes/no_such_file.stl"}) {
        const std::string path = test::testDataPath(file);
        const MeshLoadResult loaded = loadMeshFile(path);
        QVERIFY(!loaded.mesh);
        QVERIFY2(loaded.error.find(path) != std::string::npos, loaded.error.c_str()); // names the file
    }
}

void TestMeshes::cacheLoadsEachFileOnce()
{
    MeshCache cache;
    const std::string path = test::testDataPath("meshes/box_binary.stl");
    // four threads asking at once share one load
    std::vector<std::shared_ptr<const CpuMesh>> meshes(4);
    std::vector<std::thread> threads;
    for (std::size_t i = 0; i < meshes.size(); ++i)
        threads.emplace_back([&, i] { meshes[i] = cache.get(path).mesh; });
    for (std::thread& thread : threads)
        thread.join();
    for (const auto& mesh : meshes)
        QCOMPARE(mesh.get(), meshes[0].get());
    QVERIFY(meshes[0]);
    QCOMPARE(cache.size(), std::size_t(1));
    QCOMPARE(cache.peek(path).mesh.get(), meshes[0].get());
    QVERIFY(!cache.peek(test::testDataPath("meshes/box.obj")).mesh); // peek never loads
}

void TestMeshes::backgroundJobReportsProgress()
{
    auto cache = std::make_shared<MeshCache>();
    std::vector<std::string> paths;
    for (const char* file : {"meshes/box_binary.stl", "meshes/box.obj", "meshes/box_binary.stl", "meshes/tall_zup.dae",
                             "meshes/not_a_mesh.stl", "meshes/box.obj"})
        paths.push_back(test::testDataPath(file));
    MeshLoadJob job(cache, paths, 2);
    QCOMPARE(job.total(), 4); // distinct files
    QTRY_VERIFY_WITH_TIMEOUT(job.done(), 10000);
    QCOMPARE(job.progress(), 1.0);
    QCOMPARE(cache->size(), std::size_t(4));
    QVERIFY(cache->peek(paths[0]).mesh);
    QVERIFY(!cache->peek(paths[4]).mesh); // the unreadable one, loaded once and failed
}

void TestMeshes::robotVisualsFromUrdf()
{
    MeshCache cache;
    std::vector<Warning> urdfWarnings;
    const auto visuals = visualsOf("meshes/formats.urdf", cache, &urdfWarnings);
    QVERIFY(visuals);
    const Model& model = *visuals->model;
    const auto partsOf = [&](const char* link) -> const std::vector<VisualPart>& {
        return visuals->links[std::size_t(model.findLink(link))].parts;
    };
    // several visuals per link
    QCOMPARE(partsOf("ascii_stl").size(), std::size_t(2));
    // millimetres: the URDF's 0.001 scale makes the 100 mm cube 0.1 m
    const Eigen::AlignedBox3d& mm = visuals->links[std::size_t(model.findLink("millimetre_stl"))].bounds;
    QVERIFY(mm.sizes().isApprox(Eigen::Vector3d(0.1, 0.1, 0.1), 1e-5));
    // the OBJ has no URDF material, so its file colour is kept
    QVERIFY(partsOf("obj")[0].useMeshColors && partsOf("obj")[0].mesh->subMeshes[0].hasColor);
    // both COLLADA files stand 0.3 m tall
    for (const char* link : {"dae_zup", "dae_yup"}) {
        const Eigen::AlignedBox3d& box = visuals->links[std::size_t(model.findLink(link))].bounds;
        QVERIFY2(std::abs(box.sizes().z() - 0.3) < 1e-5, link);
    }
}

void TestMeshes::mirroredPartIsFlagged()
{
    MeshCache cache;
    const auto visuals = visualsOf("meshes/mirrored.urdf", cache);
    QVERIFY(visuals);
    QVERIFY(visuals->warnings.empty());
    const Model& model = *visuals->model;
    const VisualPart& original = visuals->links[std::size_t(model.findLink("original"))].parts.at(0);
    const VisualPart& mirrored = visuals->links[std::size_t(model.findLink("mirrored"))].parts.at(0);
    QVERIFY(!original.mirrored);
    QVERIFY(mirrored.mirrored);
    // one file, loaded once, used by two links
    QCOMPARE(original.mesh.get(), mirrored.mesh.get());
    QCOMPARE(cache.size(), std::size_t(1));
    // the mirror image lies on the other side of x = 0
    const Eigen::AlignedBox3d& box = visuals->links[std::size_t(model.findLink("mirrored"))].bounds;
    QVERIFY(box.min().isApprox(Eigen::Vector3d(-0.15, -0.05, -0.05), 1e-5));
    QVERIFY(box.max().isApprox(Eigen::Vector3d(-0.05, 0.05, 0.05), 1e-5));
}

void TestMeshes::missingMeshesGetStandIns()
{
    MeshCache cache;
    const auto visuals = visualsOf("meshes/formats.urdf", cache);
    QVERIFY(visuals);
    const Model& model = *visuals->model;
    // one warning per stand-in, naming the link and the file
    QCOMPARE(visuals->warnings.size(), std::size_t(2));
    QVERIFY(visuals->warnings[0].message().find("does_not_exist.stl") != std::string::npos);
    QVERIFY(visuals->warnings[0].message().find("missing") != std::string::npos);
    QVERIFY(visuals->warnings[1].message().find("not_a_mesh.stl") != std::string::npos);
    QVERIFY(visuals->warnings[1].message().find("unreadable") != std::string::npos);
    // "missing" has a collision box: it stands in, where the collision is
    const LinkVisuals& missing = visuals->links[std::size_t(model.findLink("missing"))];
    QCOMPARE(missing.parts.size(), std::size_t(1));
    QVERIFY(missing.parts[0].placeholder);
    QVERIFY(missing.bounds.min().isApprox(Eigen::Vector3d(-0.1, -0.05, 0.0), 1e-5));
    QVERIFY(missing.bounds.max().isApprox(Eigen::Vector3d(0.1, 0.05, 0.1), 1e-5));
    // "unreadable" has none: a placeholder box
    const LinkVisuals& unreadable = visuals->links[std::size_t(model.findLink("unreadable"))];
    QVERIFY(unreadable.parts.at(0).placeholder);
    QVERIFY(unreadable.bounds.sizes().isApprox(Eigen::Vector3d::Constant(0.05), 1e-5));
}

QTEST_GUILESS_MAIN(TestMeshes)
#include "test_meshes.moc"
