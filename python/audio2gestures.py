"""The audio2gestures generator of DR² in PyTorch, laid out exactly as docs/design.md's network
table, so that its state_dict names, shapes and dtypes are those of vkgesture's checkpoints
and `load_state_dict(strict=True)` takes a checkpoint's generator tensors (everything but
"disc." and "optim."). Used by crosscheck.py (parity of forward and training steps) and by
pytorch_baseline.py (vkgesture-baselines' PyTorch rows). Input: features N x 128 x 29 and the
initial pose N x 59 (62 standing); output N x 69 x 128 (72) = face 10 ‖ body 35 (38) ‖
hands 24, in normalised units."""

import torch
import torch.nn.functional as F
from torch import nn

SLOPE = 0.2  # LeakyReLU everywhere
FACE, HANDS = 10, 24


class AudioConvBlock(nn.Module):
    """pad time (before, after) -> Conv2d -> LeakyReLU -> BatchNorm2d; time is H of the
    N x C x T x F input."""

    def __init__(self, cin, cout, kernel, stride, pad):
        super().__init__()
        self.pad = pad
        self.conv = nn.Conv2d(cin, cout, kernel, stride=stride)
        self.bn = nn.BatchNorm2d(cout)

    def forward(self, x):
        x = F.pad(x, (0, 0, self.pad[0], self.pad[1]))
        return self.bn(F.leaky_relu(self.conv(x), SLOPE))


class DownBlock(nn.Module):
    def __init__(self, channels):
        super().__init__()
        self.conv = nn.Conv1d(channels, channels, 4, stride=2, padding=1)
        self.bn = nn.BatchNorm1d(channels)

    def forward(self, x):
        return self.bn(F.leaky_relu(self.conv(x), SLOPE))


class UpBlock(nn.Module):
    def __init__(self, cin, cout):
        super().__init__()
        self.conv = nn.ConvTranspose1d(cin, cout, 4, stride=2, padding=1)
        self.bn = nn.BatchNorm1d(cout)

    def forward(self, x):
        return self.bn(F.relu(self.conv(x)))


class UNet1d(nn.Module):
    """Four levels down, four up; up.0 reads down.3, up.i (i > 0) its predecessor
    concatenated with down.(3 - i)."""

    def __init__(self, channels, levels=4):
        super().__init__()
        self.down = nn.ModuleList(DownBlock(channels) for _ in range(levels))
        self.up = nn.ModuleList(
            UpBlock(channels if i == 0 else 2 * channels, channels) for i in range(levels)
        )

    def forward(self, x):
        skips = []
        for block in self.down:
            x = block(x)
            skips.append(x)
        for i, block in enumerate(self.up):
            if i > 0:
                x = torch.cat([x, skips[len(skips) - 1 - i]], dim=1)
            x = block(x)
        return x


class AudioEncoder(nn.Module):
    def __init__(self, width, frames):
        super().__init__()
        self.frames = frames
        self.c1 = AudioConvBlock(1, width // 8, 4, 2, (1, 1))
        self.c2 = AudioConvBlock(width // 8, width // 2, 4, 2, (1, 1))
        self.c3 = AudioConvBlock(width // 2, width, 4, 1, (1, 2))
        self.c4 = AudioConvBlock(width, width, (3, 1), 1, (1, 1))
        self.unet = UNet1d(width)

    def forward(self, features):
        x = features.unsqueeze(1)  # N x 1 x T x 29
        x = self.c4(self.c3(self.c2(self.c1(x))))
        x = x.reshape(x.shape[0], x.shape[1], -1)  # C x H x W -> C x (H W), row-major
        x = F.interpolate(x, size=self.frames, mode="linear", align_corners=False)
        return self.unet(x)


class PoseEncoder(nn.Module):
    def __init__(self, pose, width):
        super().__init__()
        self.l1 = nn.Linear(pose, width // 2)
        self.l2 = nn.Linear(width // 2, width // 2)
        self.l3 = nn.Linear(width // 2, width // 8)

    def forward(self, p):
        return self.l3(F.leaky_relu(self.l2(F.leaky_relu(self.l1(p), SLOPE)), SLOPE))


class Decoder(nn.Module):
    def __init__(self, cin, hidden, cout):
        super().__init__()
        self.c1 = nn.Conv1d(cin, hidden, 3, padding=1)
        self.c2 = nn.Conv1d(hidden, hidden, 3, padding=1)
        self.c3 = nn.Conv1d(hidden, cout, 3, padding=1)

    def forward(self, x):
        return self.c3(F.leaky_relu(self.c2(F.leaky_relu(self.c1(x), SLOPE)), SLOPE))


class Audio2Gestures(nn.Module):
    """width 256 is docs/design.md's network; narrower widths scale every layer as vkgesture's
    Audio2GesturesConfig does (c1 = w/8, c2 = w/2, pose hidden w/2, pose feature w/8)."""

    def __init__(self, width=256, translation=False, frames=128):
        super().__init__()
        if width < 8 or width % 8:
            raise ValueError(f"width must be a positive multiple of 8, got {width}")
        self.frames = frames
        self.body_outputs = 38 if translation else 35
        pose = self.body_outputs + HANDS
        self.audio = AudioEncoder(width, frames)
        self.pose = PoseEncoder(pose, width)
        joined = width + width // 8
        self.face = Decoder(joined, width, FACE)
        self.body = Decoder(joined, width, self.body_outputs)
        self.hand = Decoder(joined, width, HANDS)

    def forward(self, features, initial_pose):
        audio = self.audio(features)
        pose = self.pose(initial_pose).unsqueeze(2).expand(-1, -1, audio.shape[2])
        joined = torch.cat([audio, pose], dim=1)
        return torch.cat([self.face(joined), self.body(joined), self.hand(joined)], dim=1)


def generator_state(tensors):
    """A checkpoint's generator tensors: everything but the discriminator's and the
    optimizer's."""
    return {
        name: torch.from_numpy(array)
        for name, array in tensors.items()
        if not name.startswith(("disc.", "optim."))
    }


def config_of(tensors):
    """(width, translation) of a checkpoint's generator, as vkgesture reads them."""
    width = tensors["audio.c3.conv.weight"].shape[0]
    translation = tensors["body.c3.weight"].shape[0] == 38
    return int(width), bool(translation)
