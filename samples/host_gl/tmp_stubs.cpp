#include "pictures.hpp"
bool writeLodStripPicture(const PictureJob&, std::string& e) { e="todo"; return false; }
bool writeSkeletonStripPicture(const PictureJob&, std::string& e) { e="todo"; return false; }
bool writeMotionStripPicture(const PictureJob&, std::string& e) { e="todo"; return false; }
bool measureError(const PictureJob&, int, int, ErrorMeasure&, Image*, std::string& e) { e="todo"; return false; }
bool writeErrorPicture(const PictureJob&, std::string& e) { e="todo"; return false; }
