// The pictures host_gl writes with --out DIR (each is one function, one file).
#pragma once
#include <string>
#include <vector>

#include "crowd.hpp"
#include "renderer.hpp"

struct PictureJob {
    Renderer* renderer = nullptr;
    std::vector<CharacterType> types;  // the crowd's types; the strips use the first
    std::string out_dir;
    uint32_t characters = 300;
    bool incremental = false;
    bool lod = true;  // false: the error measure's "LoD" crowd is at full detail too
    float pixel_tolerance = 1.0f;  // the screen-error controller's bound, pixels (error.png, --check)
    float crowd_tolerance = 4.0f;  // crowd.png's bound: looser, so that the levels show at 720p
};

bool writeCrowdPicture(const PictureJob& job, std::string& error);      // crowd.png
bool writeLodStripPicture(const PictureJob& job, std::string& error);   // lod_strip.png
bool writeSkeletonStripPicture(const PictureJob& job, std::string& error);  // skeleton_strip.png
bool writeMotionStripPicture(const PictureJob& job, std::string& error);    // motion_strip.png

// The full-detail and LoD renders of one crowd from one camera, compared pixel by pixel.
struct ErrorMeasure {
    double differing_share = 0;       // pixels whose color differs, over all pixels
    double covered_share = 0;         // pixels covered by a character in the full-detail render
    double max_silhouette_shift = 0;  // pixels: the largest distance from a character's silhouette
                                      // pixel in one render to its silhouette in the other
    double predicted_max_error = 0;   // pixels: mlod's projected error, the largest over the crowd
    int width = 0, height = 0;
};
bool measureError(const PictureJob& job, int width, int height, ErrorMeasure& out, Image* picture,
                  std::string& error);
bool writeErrorPicture(const PictureJob& job, std::string& error);  // error.png
