"""English vocabulary of the 3C-assembly cell (NL2BT Table 3, ``stdlib_skills/assembly.skill``).

Words the hand-written robustness set uses to probe generalisation (swing,
kill, seat, wiggle, hand, glue, sort, calibrate, screw, bracket, frame, back
cover) are deliberately absent from every list here.
"""

from __future__ import annotations

# --- the world's symbols and how people name them --------------------------------

OBJECTS: dict[str, list[str]] = {
    "front_camera": [
        "front camera", "camera", "front cam", "camera module", "front camera module",
        "front-facing camera", "selfie camera", "cam module", "front facing camera",
        "camera unit", "front camera part", "small camera",
    ],
    "ffc": [
        "FFC", "ffc", "Ffc", "flexible flat cable", "flat flexible cable", "ribbon cable",
        "flex cable", "flat cable", "cable", "FFC cable", "ffc cable", "flex ribbon",
        "ribbon", "flexible cable", "flat ribbon cable", "FPC cable",
    ],
    "sim_card": [
        "SIM", "sim", "SIM card", "sim card", "Sim card", "sim tray card", "simcard",
        "SIM chip", "card", "nano SIM", "nano-SIM card", "nano sim card", "micro sim",
        "SIM tray", "sim-card", "phone card",
    ],
}

LOCATIONS: dict[str, list[str]] = {
    "material_box": [
        "material box", "box", "parts box", "material bin", "bin", "material tray",
        "supply box", "storage box", "feeder", "parts bin", "material container",
        "component box", "materials box", "input tray",
    ],
    "platform": [
        "platform", "work platform", "staging platform", "table", "stage", "workbench",
        "fixture", "holder", "flipping platform", "intermediate platform", "buffer",
        "work table", "assembly platform", "middle platform",
    ],
    "phone": [
        "phone", "handset", "smartphone", "phone body", "mobile phone", "device",
        "cell phone", "phone housing", "mobile", "phone shell", "cellphone", "smart phone",
    ],
    "camera_slot": [
        "camera slot", "camera hole", "camera socket", "camera bay", "front camera slot",
        "camera mount", "lens slot", "camera opening", "camera cutout",
    ],
    "ffc_connector": [
        "FFC connector", "ffc connector", "connector", "cable connector", "ffc socket",
        "flex connector", "ribbon connector", "connector port", "board connector",
        "FFC port", "cable socket", "ZIF connector",
    ],
    "sim_slot": [
        "SIM slot", "sim slot", "sim tray", "card slot", "sim card slot", "SIM socket",
        "sim holder", "slot", "tray slot", "SIM card slot", "card tray", "sim port",
    ],
}

#: Parts that are not in the cell: a taught skill may name anything.
NEW_OBJECTS: list[str] = [
    "battery", "speaker", "lens", "microphone", "charging port", "vibration motor",
    "antenna", "display panel", "screen", "gasket", "button", "logic board", "chip",
    "heat sink", "parts", "components", "pieces", "red part", "blue cap", "component A",
    "part 3", "part number 7", "widget", "housing", "cover plate", "adhesive tape", "label",
    "sensor", "camera lens", "earpiece", "fan", "motherboard", "power button",
    "volume key", "rubber seal", "shield can", "spring", "clip", "washer", "nut", "bolt",
    "pin", "USB port", "headphone jack", "flash module", "fingerprint sensor", "keyboard",
    "small chip", "tray 2", "left part", "second cable", "top cover", "bottom plate",
    "glass", "cover glass", "sticker", "foam pad", "cap", "wires", "boards",
    "circuit board", "PCB", "IC", "LED", "capacitor", "resistor", "motor", "gear",
    "belt", "cup", "bottle", "block", "cube", "ball", "tile", "brick", "panel", "tray",
]

#: Places that are not in the cell.
NEW_LOCATIONS: list[str] = [
    "assembly position", "left bin", "right bin", "output tray", "conveyor",
    "conveyor belt", "home position", "start position", "charging dock", "rack",
    "shelf", "shelf 2", "station B", "jig", "drawer", "corner", "drill hole",
    "mainboard", "test station", "origin", "waste bin", "trash", "reject bin",
    "inspection station", "table edge", "pallet", "second platform", "slot 2",
    "position 4", "tray 3", "holder B", "docking station", "mold", "press", "oven",
    "scanner", "scale", "camera station", "loading area", "drop zone", "target",
    "marker", "center", "top shelf", "left side", "right corner", "storage rack",
]

DIRECTIONS: dict[str, list[str]] = {
    "up": ["up", "upward", "upwards", "Up", "UP"],
    "down": ["down", "downward", "downwards", "Down"],
    "left": ["left", "leftward", "leftwards", "Left"],
    "right": ["right", "rightward", "rightwards", "Right"],
    "forward": ["forward", "forwards", "ahead", "Forward"],
    "backward": ["backward", "backwards", "back", "rearward", "Backward"],
}
#: Directions that read "to the left" rather than "left".
SIDE_DIRECTIONS = {"left", "right"}

#: What carries out the motion; never a slot.
EFFECTORS: list[str] = [
    "arm", "robot arm", "gripper", "suction cup", "end effector", "tool", "robot",
    "manipulator", "tool head", "nozzle", "effector", "tcp", "tool tip", "cup",
]

# --- verbs -----------------------------------------------------------------------

#: MoveTo: (verb, prepositions before the destination; "" takes the destination directly).
MOVE_TO_VERBS: list[tuple[str, list[str]]] = [
    ("move", ["to", "over to", "towards", "toward", "up to", "above", "over", "on top of"]),
    ("go", ["to", "over to", "towards", "back to", "up to"]),
    ("head", ["to", "over to", "towards", "for"]),
    ("travel", ["to", "over to"]),
    ("navigate", ["to"]),
    ("proceed", ["to"]),
    ("get", ["to", "over to"]),
    ("come", ["to", "over to", "back to"]),
    ("return", ["to"]),
    ("hover", ["over", "above"]),
    ("align", ["with"]),
    ("approach", [""]),
    ("reach", [""]),
    ("visit", [""]),
    ("position yourself", ["at", "above", "over"]),
    ("make your way", ["to"]),
    ("go straight", ["to"]),
    ("move straight", ["to"]),
    ("move on", ["to"]),
    ("relocate", ["to"]),
    ("drive", ["to"]),
    ("fly", ["to", "over to"]),
    ("target", [""]),
    ("find", [""]),
    ("locate", [""]),
]

#: Move(direction).
MOVE_DIR_VERBS: list[str] = [
    "move", "go", "step", "shift", "slide", "nudge", "jog", "inch", "travel", "head",
    "drift", "translate", "back off", "scoot", "creep", "edge", "lift", "raise", "lower",
    "drop", "push", "pull", "bring it", "take it", "move it", "get", "ease",
]

#: transfer(part, des).
TRANSFER_VERBS: list[tuple[str, list[str]]] = [
    ("transfer", ["to", "onto", "into", "over to", "to the top of"]),
    ("move", ["to", "onto", "into", "over to", "on top of"]),
    ("bring", ["to", "over to", "onto", "into", "back to"]),
    ("carry", ["to", "over to", "onto"]),
    ("take", ["to", "over to", "onto", "into"]),
    ("put", ["on", "onto", "into", "in", "on top of", "inside", "back in"]),
    ("place", ["on", "onto", "into", "in", "on top of", "inside"]),
    ("deliver", ["to", "onto"]),
    ("relocate", ["to", "onto"]),
    ("shift", ["to", "onto"]),
    ("convey", ["to"]),
    ("send", ["to", "over to"]),
    ("drop", ["into", "onto", "on", "in"]),
    ("set", ["on", "onto", "down on", "in"]),
    ("lay", ["on", "onto"]),
    ("load", ["into", "onto"]),
    ("pass", ["to"]),
    ("ship", ["to"]),
    ("haul", ["to"]),
    ("transport", ["to", "onto"]),
    ("fetch", ["to"]),
    ("slide", ["into", "onto", "to"]),
    ("pick up", ["and put it on", "and drop it into"]),  # skill span is "pick up"
]

#: Verbs for skills that are not in the library yet (what a teacher introduces).
NEW_SKILL_VERBS: list[str] = [
    "assemble", "install", "insert", "mount", "attach", "fix", "fasten", "plug in",
    "connect", "stack", "inspect", "flip", "rotate", "clean", "polish", "test", "pack",
    "unpack", "secure", "press", "solder", "tighten", "loosen", "peel", "fold", "wipe",
    "scan", "check", "pick", "pick up", "grab", "lift", "push", "pull", "load", "unload",
    "put together", "set up", "hook up", "snap in", "lock", "unlock", "orient", "thread",
    "route", "tuck", "clip", "latch", "weld", "remove", "detach", "extract", "replace",
    "swap", "fit", "seal", "tape", "measure", "weigh", "heat", "paint", "spray",
    "dispense", "sand", "drill", "cut", "trim", "bend", "twist", "turn over", "shake",
    "tap", "flatten", "slot in", "mate", "join", "link", "pair", "bundle", "wrap", "stow",
    "store", "retrieve", "collect", "gather", "arrange", "organize", "line up", "center",
    "straighten", "lay out", "prepare", "build", "handle", "grasp", "grip", "hold",
    "spin", "flip over", "lubricate", "charge", "power up", "reset", "verify", "engrave",
    "stamp", "crimp", "strip", "coil", "hang", "dock", "undock", "bolt", "rivet", "nail",
    "squeeze", "pinch", "stick", "apply", "fill", "empty", "pour", "mix", "stir", "knead",
    "roll", "toss", "throw", "catch", "sweep", "brush", "dust", "rinse", "dry", "package",
    "wrap up", "box up", "tidy", "count", "sample", "probe", "grind", "file", "buff",
]

#: Nouns that name a whole skill ("the final assembly skill").
SKILL_NOUNS: list[str] = [
    "final assembly", "pick and place", "insertion", "camera assembly", "cable routing",
    "quality check", "inspection", "packing", "kitting", "docking", "card insertion",
    "pre-assembly", "sub-assembly", "rework", "cleanup", "trial run", "homing",
    "palletizing", "screen mounting", "cable assembly", "part transfer", "sim assembly",
    "ffc assembly", "camera install", "double transfer", "push in", "testing",
]

# --- pump ------------------------------------------------------------------------

PUMP_NOUNS: list[str] = [
    "pump", "vacuum", "suction", "suction cup", "vacuum pump", "air pump", "sucker",
    "vacuum gripper", "suction pump", "vacuum suction", "suction gripper", "vac",
    "vacuum cup", "sucking cup", "suction device", "vacuum generator",
]
#: "{verb} the pump".
PUMP_ON_VERBS: list[str] = [
    "open", "turn on", "switch on", "start", "activate", "enable", "engage", "power on",
    "power up", "fire up", "run", "start up", "kick on", "trigger", "use",
]
PUMP_OFF_VERBS: list[str] = [
    "close", "turn off", "switch off", "shut off", "shut down", "stop", "deactivate",
    "disable", "disengage", "power off", "power down", "cut", "release", "end",
]
#: "turn the pump on" (the particle after the noun).
PUMP_SPLIT_ON: list[str] = ["turn {} on", "switch {} on", "power {} on", "fire {} up"]
PUMP_SPLIT_OFF: list[str] = ["turn {} off", "switch {} off", "shut {} off", "power {} off"]
#: Whole phrases (labelled as the skill).
PUMP_ON_PHRASES: list[str] = [
    "suck", "start sucking", "apply suction", "suck it up", "suction on", "vacuum on",
    "pump on", "begin suction", "start the suction", "grab it with suction", "turn suction on",
]
PUMP_OFF_PHRASES: list[str] = [
    "let go", "stop sucking", "release it", "drop it", "suction off", "vacuum off",
    "pump off", "release suction", "let it go", "stop the suction", "turn suction off",
]

# --- the rest of the dialogue -------------------------------------------------------

AFFIRM: list[str] = [
    "yes", "yeah", "yep", "yup", "yea", "ya", "sure", "of course", "correct", "right",
    "that's right", "that is right", "exactly", "indeed", "affirmative", "absolutely",
    "definitely", "ok", "okay", "alright", "all right", "sounds good", "go ahead",
    "yes please", "you got it", "that's correct", "that is correct", "uh-huh", "uh huh",
    "true", "precisely", "certainly", "fine", "agreed", "yes, do it", "please do",
    "that's the one", "it is", "they are the same", "same skill", "same thing",
    "that's what I meant", "that is what I mean", "bingo", "perfect", "sure thing",
    "yes exactly", "yes indeed", "yes sir", "aye", "roger", "positive", "i agree",
    "that works", "good", "great", "fine by me", "why not", "do that", "go for it",
    "confirmed", "confirm", "I confirm", "mhm", "yess", "yes they are", "it's the same",
    "same", "they're synonyms", "that's it, yes", "yes that's the one", "spot on",
    "totally", "for sure", "you bet", "looks right", "that's fine", "sounds right",
    "yes, same skill", "yes, use that one", "ok, use it", "that one", "yes, that skill",
]
AFFIRM_TAILS: list[str] = [
    "that's right", "that's the one", "same skill", "they're the same", "I mean that one",
    "go ahead", "do it", "exactly", "correct", "please", "use that", "that's what I meant",
    "it's the same thing", "of course", "definitely", "sure",
]
DENY: list[str] = [
    "no", "nope", "nah", "no way", "not really", "negative", "wrong", "that's wrong",
    "that is wrong", "incorrect", "not that one", "that's not what I meant",
    "I don't think so", "no thanks", "not at all", "definitely not", "of course not",
    "they are different", "it's not the same", "wrong skill", "never", "not quite",
    "that's not it", "absolutely not", "no, it isn't", "no it's not", "not this one",
    "it's different", "different skill", "not the same skill", "they're not synonyms",
    "don't", "don't do that", "no, don't", "nope, wrong", "false", "not correct",
    "that's incorrect", "no sir", "nay", "nuh-uh", "I disagree", "not what I want",
    "no, something else", "it is not", "they aren't the same", "wrong guess", "bad guess",
    "no, other one", "not that", "don't use that", "no, keep them separate",
    "those are different", "no, it's a new skill", "no, that's a new one", "noo",
    "hell no", "nope, not it", "no, I meant another skill",
]
DENY_TAILS: list[str] = [
    "that's wrong", "not that one", "it's a different skill", "they're different",
    "I meant something else", "that's not it", "not the same", "wrong one", "definitely not",
    "please", "sorry", "it's new", "don't",
]
COMPLETION: list[str] = [
    "done", "all done", "I'm done", "we're done", "we are done", "finished", "that's it",
    "that is it", "that's all", "that's everything", "that is all", "the end",
    "end of lesson", "end of teaching", "teaching finished", "finished teaching",
    "I've finished teaching", "I have finished teaching you", "lesson over",
    "you've learned it", "you have learned it", "you learned it", "you've got it",
    "now you know it", "now you know how", "that's the whole thing", "that's all there is to it",
    "nothing else", "no more steps", "that was the last step", "the skill is complete",
    "skill complete", "skill learned", "this skill is done", "we are finished",
    "you're done learning", "save it", "save this skill", "remember that", "that completes it",
    "job done", "mission accomplished", "you can stop learning now", "stop teaching",
    "end skill", "that's how it's done", "and that's how you do it", "that's the end of the skill",
    "you're all set", "learning complete", "lesson complete", "the teaching is over",
    "that's the last one", "no more", "that's enough", "this is the end", "over",
    "end of the skill", "we're through", "I'm finished", "finish learning", "done teaching",
    "that concludes the lesson", "that concludes it", "we're all done here", "ok you can save it",
    "store this skill", "you have it now", "you know it now", "now you've learned it",
    "the lesson is finished", "that's the complete skill", "you got the whole skill",
    "that was everything", "that's all the steps", "no further steps", "end", "fin",
    "complete", "completed", "good job, you learned it", "well done, that's it",
    "you have successfully learned it", "you mastered it", "okay that's all",
]
UNKNOWN: list[str] = [
    "hello", "hi", "hi there", "hey there", "good morning", "good evening", "bye",
    "goodbye", "thanks", "thank you", "how are you", "how are you doing today",
    "what's the weather like", "is it going to rain", "tell me a joke", "sing a song",
    "what time is it", "what day is it", "what is your name", "who made you",
    "where are you from", "I like pizza", "the sky is blue", "my cat is sleeping",
    "I'm hungry", "I'm tired", "this is fun", "what can you do", "why", "how come",
    "do you like music", "play some music", "what's up", "how old are you",
    "are you a robot", "do you dream", "what is the meaning of life", "I love you",
    "you are funny", "that's interesting", "the coffee is cold", "my phone is broken",
    "let me think", "hmm", "uh", "um", "huh", "what", "pardon", "sorry", "wait",
    "hold on a second", "never mind", "I forgot", "nothing", "whatever", "who knows",
    "it's raining outside", "what's for lunch", "I'm going home", "see you tomorrow",
    "nice to meet you", "what do you think", "can you hear me", "testing testing",
    "is this thing on", "how does this work", "what is a behavior tree", "explain yourself",
    "what are you doing", "are you there", "I have a question", "help", "what should I do",
    "my name is Alex", "the meeting is at three", "did you watch the game",
    "book a flight to Paris", "order a pizza",
    "call my mom", "send an email to Bob", "set an alarm for seven", "what's two plus two",
    "translate this into French",
    "buy some milk", "read me the news", "is the shop open", "where is the bathroom",
    "how far is the moon", "the blue one is prettier", "I think so too", "maybe later",
    "who is the president", "why is the sky blue", "can robots feel pain",
]
#: Domain words in sentences that are no instruction (questions, remarks).
UNKNOWN_DOMAIN_TEMPLATES: list[str] = [
    "where is the {x}", "what is a {x}", "what is the {x} for", "is the {x} broken",
    "the {x} looks {adj}", "I like the {x}", "the {x} is {adj}", "how {adj} is the {x}",
    "who put the {x} there", "why is the {x} {adj}", "do you see the {x}",
    "what colour is the {x}", "is the {x} {adj}", "the {x} was {adj} yesterday",
    "I bought a new {x}", "my {x} is {adj}", "how much does the {x} cost",
    "what does {x} stand for", "can you see the {x}", "tell me about the {x}",
]
ADJECTIVES: list[str] = [
    "red", "blue", "big", "small", "broken", "new", "old", "dirty", "shiny", "heavy",
    "expensive", "cheap", "nice", "weird", "hot", "cold", "fragile", "ugly", "pretty",
]
#: Short noise: symbols, numbers, interjections that answer nothing.
UNKNOWN_NOISE: list[str] = [
    "???", "...", "!!", "123", "42", "3.14", "asdf", "qwerty", "zzz", ":)", ":(", ";)",
    "hmm?", "haha", "hehe", "ok ok ok ok ok", "blah blah", "meh", "eh", "oops", "whoa",
    "wow", "huh?", "hm", "er", "erm", "uhh", "ummm", "hmmm", "ah", "oh", "ooh", "ugh",
    "argh", "wait a sec", "one moment", "brb", "idk", "dunno", "whatever", "so", "and",
    "but", "the", "a", "x", "?", "-", "#", "@", "100%", "7", "0", "abc", "xyz", "test",
]

#: Everyday words for word salads.
COMMON_WORDS: list[str] = [
    "banana", "seven", "purple", "quickly", "the", "of", "window", "dream", "coffee",
    "river", "because", "tomorrow", "green", "sleep", "music", "paper", "cloud", "and",
    "dog", "running", "happy", "table", "under", "chair", "yellow", "forest", "idea",
    "clock", "soup", "mountain", "why", "sky", "blue", "elephant", "potato", "rain",
    "guitar", "never", "silver", "tiny", "ocean", "bread", "very", "lamp", "jump",
    "orange", "sugar", "train", "maybe", "pencil", "winter", "sing", "horse", "quiet",
]

#: Words that begin an instruction (politeness, fillers, sequencing).
INSTRUCTION_PREFIXES: list[str] = [
    "please", "please,", "could you", "can you", "would you", "would you please",
    "will you", "could you please", "can you please", "I want you to", "I'd like you to",
    "you should", "you need to", "you have to", "you must", "you can", "now", "now,",
    "so", "so,", "okay", "okay,", "ok", "ok,", "ok so", "um", "uh", "umm,", "uh,", "er,",
    "alright,", "alright", "all right,", "well,", "hmm,", "right,", "next", "next,",
    "then", "then,", "and then", "and", "after that,", "afterwards,", "finally,", "first",
    "first,", "first of", "to start,", "now let's", "let's", "go ahead and",
    "please go ahead and", "try to", "just", "robot,", "hey robot,", "hey,", "good,",
    "great,", "nice,", "perfect,", "good, now", "great, next", "okay, now", "so now",
    "and now", "now please", "next step:", "step one:", "step 1:", "step 2:", "step 3,",
    "1.", "2.", "3)", "4.", "second,", "third,", "lastly,", "oh, and", "also,", "also",
    "then please", "ok then", "right, now", "fine,", "yes,", "good job, now",
]
#: Prefixes that need no verb after them.
FILLER_PREFIXES: list[str] = [
    "so", "so,", "okay", "okay,", "ok", "ok,", "um", "uh", "umm,", "now", "now,", "next",
    "next,", "then", "then,", "and then", "first,", "finally,", "robot,", "hey robot,",
    "good,", "great,", "step 1:", "1.", "2.", "please", "please,", "and", "alright,", "well,",
]
INSTRUCTION_SUFFIXES: list[str] = [
    "please", ", please", "now", "for me", "thanks", ", thanks", "thank you",
    ", thank you", "again", "carefully", "slowly", "quickly", "gently", "right away",
    "if you can", "if possible", "next", ", ok", ", okay?", "as well", "too", "now please",
    "first", "then", "immediately", "at once", "when ready", "straight away", "for now",
]
OTHER_PREFIXES: list[str] = [
    "um", "uh", "umm,", "well,", "hmm,", "ok", "okay,", "so", "so,", "oh,", "ah,",
    "er,", "alright,", "and", "right,", "well", "hm,",
]
OTHER_SUFFIXES: list[str] = ["", "then", "now", "robot", "thanks", "please", "I think", "I guess"]
COMPLETION_PREFIXES: list[str] = [
    "ok", "okay,", "alright,", "great,", "good,", "so", "and", "well,", "right,", "perfect,",
    "nice,", "good job,", "well done,", "excellent,", "cool,", "awesome,", "now",
    "ok so", "and so", "so yeah,", "um", "uh,",
]
COMPLETION_SUFFIXES: list[str] = [
    "now", "for now", "thanks", "thank you", "robot", "for today", "here", "with this skill",
    "with that", "good job", "well done",
]

AMOUNTS: list[str] = [
    "a bit", "a little", "a little bit", "slightly", "a tad", "a touch", "some",
    "a little more", "a step", "one step", "two steps", "a few steps", "a short way",
    "a few millimeters", "half a centimeter", "just a hair", "a small amount", "more",
    "some more", "a lot", "further", "once", "twice", "a notch", "by a step",
]
UNITS: list[str] = [
    "cm", "centimeters", "centimetres", "mm", "millimeters", "millimetres", "inches", "units",
    "steps",
]
NUMBER_WORDS: list[str] = ["one", "two", "three", "four", "five", "ten", "twenty"]
