#include "fitting/fit_folder.h"

#include <algorithm>
#include <string>

#include "io/error.h"

namespace vkg::fitting {

FolderFit fit_keypoint_folder(const body::Model& model, const std::filesystem::path& folder,
                              const FolderFitOptions& options) {
  FolderFit result;
  result.frames = read_keypoint_folder(folder);
  if (std::all_of(result.frames.begin(), result.frames.end(),
                  [](const KeypointFrame& f) { return f.people.empty(); }))
    throw InputError(folder.string() + ": no person in any of its " +
                     std::to_string(result.frames.size()) + " frames; nothing to fit");
  const std::vector<PersonKeypoints> track = track_person(result.frames, options.person);
  VideoFitter fitter(model, options.fit);
  result.fits.reserve(track.size());
  for (const PersonKeypoints& person : track) {
    result.fits.push_back(fitter.fit(person));
    result.seconds += result.fits.back().seconds;
    if (options.on_frame) options.on_frame(result.fits.size(), track.size(), result.fits.back());
  }
  result.motion =
      smooth_motion(to_motion(model, result.fits, options.frame_rate), options.smoothing);
  return result;
}

}  // namespace vkg::fitting
