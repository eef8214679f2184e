#!/usr/bin/env python3
"""The whole task in lockstep where the operator speaks instead of pressing (issue #16): utterances
generated now with espeak-ng (hri_assembly_task.voice.corpus) are played at their real pace by
voice_node (its ~play topic: the path after the audio source is the microphone's), which sends
the commands on the GUI's own topic.

"robot stop" in ALIGNMENT -> SAFE_HOLD (cause: operator); "robot resume" -> ALIGNMENT again;
once the profiles are in contact and still in ASSEMBLY, "assembly done" -> RELEASE, RETREAT, DONE.
Every utterance is on /voice_node/heard with its confidence and the threshold. Like a person told
"Not sure", the operator says a refused command again (another of espeak-ng's voices, at most
three times): bench/bench_voice.py measures how often that is needed.
"""

import threading
import time
import unittest

import rospy
import rostest

from hri_assembly_task.msg import TaskInfo, VoiceCommand
from hri_assembly_task.ros.scripted_operator import ScriptedOperator
from hri_assembly_task.voice.corpus import Corpus
from std_msgs.msg import String


class Heard:
    def __init__(self):
        self.lock = threading.Lock()
        self.msgs = []
        rospy.Subscriber("/voice_node/heard", VoiceCommand, self.on_msg, queue_size=50)

    def on_msg(self, m):
        with self.lock:
            self.msgs.append(m)

    def actions(self):
        with self.lock:
            return [(m.action, m.outcome) for m in self.msgs]

    def count(self):
        with self.lock:
            return len(self.msgs)

    def wait_new(self, n, timeout):
        t0 = time.monotonic()
        while self.count() <= n and time.monotonic() - t0 < timeout and not rospy.is_shutdown():
            time.sleep(0.02)
        with self.lock:
            return self.msgs[n:]


VOICES = ("en-us", "en-us+f2", "en-us+m3")


class TestVoicePipeline(unittest.TestCase):
    def wait_for(self, op, predicate, what, timeout):
        t0 = time.monotonic()
        while not rospy.is_shutdown():
            with op._lock:
                st = op.status
            if st is not None and predicate(st):
                return st
            self.assertLess(time.monotonic() - t0, timeout, f"{what}: still {st.state if st else None} ({st.alert if st else ''})")
            time.sleep(0.02)

    def speak(self, text, action):
        """Say ``text`` until voice_node sends ``action`` (at most once per voice of VOICES)."""
        for voice in VOICES:
            n = self.heard.count()
            self.play.publish(String(data=str(self.clips[(text, voice)])))
            new = self.heard.wait_new(n, 30.0)
            if any(m.action == action and m.outcome == "sent" for m in new):
                return
        self.fail(f"'{text}' never sent: {self.heard.actions()}")

    def test_spoken_stop_resume_assembly_done(self):
        corpus = Corpus()
        self.clips = {(text, voice): corpus.clip(text, voice, 150).path
                      for text in ("robot stop", "robot resume", "assembly done") for voice in VOICES}
        heard = self.heard = Heard()
        play = self.play = rospy.Publisher("/voice_node/play", String, queue_size=10)
        op = ScriptedOperator()
        states = []

        def watch():
            last = None
            while not rospy.is_shutdown():
                with op._lock:
                    st = op.status
                if st is not None and st.state != last:
                    states.append(st.state)
                    last = st.state
                time.sleep(0.005)

        threading.Thread(target=watch, daemon=True).start()
        self.wait_for(op, lambda s: s.state == "IDLE" and op._gripper_node_up(), "system up", 180.0)
        t0 = time.monotonic()
        while play.get_num_connections() == 0:
            self.assertLess(time.monotonic() - t0, 60.0, "voice_node does not listen on /voice_node/play")
            time.sleep(0.1)
        op._send(TaskInfo.CMD_START)
        self.wait_for(op, lambda s: s.state == "ALIGNMENT", "ALIGNMENT", 300.0)
        self.speak("robot stop", "stop")
        st = self.wait_for(op, lambda s: s.state == "SAFE_HOLD", "SAFE_HOLD after 'robot stop'", 60.0)
        self.assertIn("operator: stopped by the operator", st.alert)
        self.assertIn("SAFE_HOLD in ALIGNMENT", st.alert)
        self.speak("robot resume", "resume")
        self.wait_for(op, lambda s: s.state == "ALIGNMENT", "ALIGNMENT after 'robot resume'", 60.0)
        self.wait_for(op, lambda s: s.state == "ASSEMBLY", "ASSEMBLY", 300.0)
        t0 = time.monotonic()
        while not (op._still_for(op.settle_hold) and op._in_contact()):
            self.assertLess(time.monotonic() - t0, 120.0, "profiles not in contact and still in ASSEMBLY")
            time.sleep(0.05)
        self.speak("assembly done", "assembly_done")
        self.wait_for(op, lambda s: s.state == "DONE", "DONE after 'assembly done'", 300.0)
        t0 = time.monotonic()   # the watcher polls on its own thread: let it see DONE too (CI: it had not yet)
        while (not states or states[-1] != "DONE") and time.monotonic() - t0 < 2.0:
            time.sleep(0.01)
        corpus.close()
        expected = ["IDLE", "APPROACH", "PRE_GRASP", "GRASP", "LIFT", "ALIGNMENT", "SAFE_HOLD", "ALIGNMENT",
                    "ASSEMBLY", "RELEASE", "RETREAT", "DONE"]
        self.assertEqual(states, expected)
        self.assertEqual([a for a in heard.actions() if a[1] == "sent"],
                         [("stop", "sent"), ("resume", "sent"), ("assembly_done", "sent")], heard.actions())
        with heard.lock:
            for m in heard.msgs:
                if m.outcome == "sent":
                    self.assertGreaterEqual(m.confidence, m.threshold)
                    self.assertGreater(m.latency_ms, 0.0)


if __name__ == "__main__":
    rospy.init_node("test_voice_pipeline")
    rostest.rosrun("hri_assembly_task", "voice_pipeline", TestVoicePipeline)
