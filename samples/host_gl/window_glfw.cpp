// --window: the crowd in a GLFW window with a free camera (WASD to move, Q/E down/up,
// drag with the left mouse button to look, T toggles the mesh-level tint, Esc quits).
#include <cmath>
#include <cstdio>

#define GLFW_INCLUDE_NONE  // the GL declarations come from gl_api.hpp (glcorearb.h)
#include <GLFW/glfw3.h>

#include "scene.hpp"
#include "window.hpp"

namespace {
void* glfwLoader(const char* name) { return reinterpret_cast<void*>(glfwGetProcAddress(name)); }
}  // namespace

int runWindow(const PictureJob& job_in) {
    if (!glfwInit()) {
        std::fprintf(stderr, "mlod_host_gl: GLFW could not start (no display?)\n");
        return 3;
    }
    glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
    glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
    glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
    glfwWindowHint(GLFW_SAMPLES, 4);
    GLFWwindow* window = glfwCreateWindow(1280, 720, "mlod host_gl", nullptr, nullptr);
    if (!window) {
        std::fprintf(stderr, "mlod_host_gl: no OpenGL 3.3 core window\n");
        glfwTerminate();
        return 3;
    }
    glfwMakeContextCurrent(window);
    glfwSwapInterval(1);
    int status = 1;
    {
        std::string error;
        PictureJob job = job_in;
        Renderer renderer;
        Crowd crowd;
        Camera camera;
        camera.eye = v3(0, 1.7f, 0);
        camera.target = v3(0, 0.2f, 40);
        CrowdOptions options;
        options.max_characters = job.characters;
        options.incremental = job.incremental;
        CrowdLayout layout;
        layout.characters = job.characters;
        if (!gl::load(glfwLoader) || !renderer.init(error) || !buildTypes(job.types, error) ||
            !crowd.create(job.types, options, error) || !spawnCrowd(crowd, job.types, layout, camera, error)) {
            std::fprintf(stderr, "mlod_host_gl: %s\n", error.c_str());
        } else {
            float yaw = 0, pitch = -0.04f;
            double last = glfwGetTime(), mx = 0, my = 0;
            bool tint = true, t_down = false;
            glfwGetCursorPos(window, &mx, &my);
            status = 0;
            while (!glfwWindowShouldClose(window) && glfwGetKey(window, GLFW_KEY_ESCAPE) != GLFW_PRESS) {
                glfwPollEvents();
                const double now = glfwGetTime();
                const float dt = float(std::fmin(now - last, 0.1));
                last = now;
                double x, y;
                glfwGetCursorPos(window, &x, &y);
                if (glfwGetMouseButton(window, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS) {
                    yaw -= float(x - mx) * 0.004f;
                    pitch = std::fmax(-1.5f, std::fmin(1.5f, pitch - float(y - my) * 0.004f));
                }
                mx = x, my = y;
                const V3 forward = v3(std::sin(yaw) * std::cos(pitch), std::sin(pitch), std::cos(yaw) * std::cos(pitch));
                const V3 right = normalize(cross(forward, v3(0, 1, 0)));
                const float speed = (glfwGetKey(window, GLFW_KEY_LEFT_SHIFT) == GLFW_PRESS ? 30.0f : 6.0f) * dt;
                auto key = [&](int k) { return glfwGetKey(window, k) == GLFW_PRESS ? 1.0f : 0.0f; };
                camera.eye = camera.eye + forward * (speed * (key(GLFW_KEY_W) - key(GLFW_KEY_S))) +
                             right * (speed * (key(GLFW_KEY_D) - key(GLFW_KEY_A))) +
                             v3(0, speed * (key(GLFW_KEY_E) - key(GLFW_KEY_Q)), 0);
                camera.target = camera.eye + forward;
                const bool t_now = key(GLFW_KEY_T) > 0;
                if (t_now && !t_down) tint = !tint;
                t_down = t_now;
                glfwGetFramebufferSize(window, &camera.width, &camera.height);
                if (camera.width <= 0 || camera.height <= 0) continue;  // minimized
                if (!runFrames(crowd, camera, 1, dt, error)) {
                    std::fprintf(stderr, "mlod_host_gl: %s\n", error.c_str());
                    status = 1;
                    break;
                }
                renderer.beginWindow(camera.width, camera.height, Rgba{168, 196, 222, 255});
                renderer.setViewProjection(camera.viewProjection());
                renderer.drawGround(400.0f, 2.0f, Rgba{120, 128, 112, 255});
                crowd.draw(renderer, tint);
                glfwSwapBuffers(window);
            }
        }
    }
    glfwDestroyWindow(window);
    glfwTerminate();
    return status;
}
