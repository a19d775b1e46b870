# Something the attention node noticed, on /overtAttention/events (queue 50, not latched):
# a controller waits on these instead of polling /overtAttention/mode.
# (String constants take the rest of the line, so no comments after them.)
string PERSON_TRACKED=person_tracked
string PERSON_LOST=person_lost
string ENGAGED=engaged
string DISENGAGED=disengaged
string GAZE_SHIFT_STARTED=gaze_shift_started
string GAZE_SHIFT_DONE=gaze_shift_done
string SEEK_FOUND=seek_found
string SEEK_FAILED=seek_failed

# stamp: when it happened (person_tracked: when the image was taken); frame_id empty
Header header
# one of the constants above
string kind
# the face label of the person concerned, "" if none
string person
# the person's or the gaze's direction, base frame, radians (yaw positive left, pitch
# positive down); NaN when not meaningful
float64 yaw
float64 pitch
