"""SyncNet architecture: syncnet_python parameter names/shapes, loading saved weights, loader errors."""

import pytest

torch = pytest.importorskip("torch")

from singingbot.errors import MissingResourceError  # noqa: E402
from singingbot.metrics.syncnet_model import SyncNet, load_syncnet  # noqa: E402

# (key, shape) of every learnable tensor in syncnet_python's SyncNetModel.S (num_layers_in_fc_layers=1024)
EXPECTED_SHAPES = {
    "netcnnaud.0.weight": (64, 1, 3, 3),
    "netcnnaud.4.weight": (192, 64, 3, 3),
    "netcnnaud.8.weight": (384, 192, 3, 3),
    "netcnnaud.11.weight": (256, 384, 3, 3),
    "netcnnaud.14.weight": (256, 256, 3, 3),
    "netcnnaud.18.weight": (512, 256, 5, 4),
    "netfcaud.0.weight": (512, 512),
    "netfcaud.1.running_var": (512,),
    "netfcaud.3.weight": (1024, 512),
    "netfclip.3.bias": (1024,),
    "netcnnlip.0.weight": (96, 3, 5, 7, 7),
    "netcnnlip.4.weight": (256, 96, 1, 5, 5),
    "netcnnlip.8.weight": (256, 256, 1, 3, 3),
    "netcnnlip.11.weight": (256, 256, 1, 3, 3),
    "netcnnlip.14.weight": (256, 256, 1, 3, 3),
    "netcnnlip.18.weight": (512, 256, 1, 6, 6),
    "netcnnlip.19.running_mean": (512,),
}
# BatchNorm layers sit right after each conv / first linear
BN_INDICES = {
    "netcnnaud": (1, 5, 9, 12, 15, 19),
    "netcnnlip": (1, 5, 9, 12, 15, 19),
    "netfcaud": (1,),
    "netfclip": (1,),
}


def test_state_dict_keys_and_shapes_match_syncnet_python():
    state = SyncNet().state_dict()
    for key, shape in EXPECTED_SHAPES.items():
        assert tuple(state[key].shape) == shape, key
    learnable = [k for k in state if not k.endswith(("running_mean", "running_var", "num_batches_tracked"))]
    conv_linear = [k for k in learnable if k.endswith(".weight") and state[k].ndim > 1]
    assert len(conv_linear) == 6 + 6 + 2 + 2  # 6 audio convs, 6 lip convs, 2 linears per fc head
    for prefix, idx in BN_INDICES.items():
        for i in idx:
            for suffix in ("weight", "bias", "running_mean", "running_var"):
                assert f"{prefix}.{i}.{suffix}" in state
    n_params = sum(p.numel() for p in SyncNet().parameters())
    assert n_params == 13_631_616


def test_forward_shapes():
    model = SyncNet().eval()
    with torch.inference_mode():
        assert model.forward_aud(torch.zeros(2, 1, 13, 20)).shape == (2, 1024)
        assert model.forward_lip(torch.zeros(2, 3, 5, 224, 224)).shape == (2, 1024)


def test_saved_weights_load_and_reproduce_outputs(tmp_path):
    torch.manual_seed(3)
    model = SyncNet().eval()
    for m in model.modules():  # non-trivial BN statistics so that they must be loaded too
        if isinstance(m, torch.nn.modules.batchnorm._BatchNorm):
            m.running_mean.uniform_(-0.5, 0.5)
            m.running_var.uniform_(0.5, 2.0)
    path = tmp_path / "syncnet_test.model"
    state = {k: v for k, v in model.state_dict().items() if not k.endswith("num_batches_tracked")}  # like the 2018 file
    torch.save(state, path)
    loaded = load_syncnet(path)
    assert not loaded.training
    x = torch.randn(3, 1, 13, 20)
    with torch.inference_mode():
        torch.testing.assert_close(loaded.forward_aud(x), model.forward_aud(x))
        assert not torch.allclose(SyncNet().eval().forward_aud(x), model.forward_aud(x))


def test_missing_file_message(tmp_path):
    with pytest.raises(MissingResourceError, match=r"nope\.model: SyncNet weights file not found$"):
        load_syncnet(tmp_path / "nope.model")


def test_foreign_state_dict_is_rejected(tmp_path):
    path = tmp_path / "other.model"
    torch.save({"conv.weight": torch.zeros(3)}, path)
    with pytest.raises(
        MissingResourceError, match=r"other\.model: not a syncnet_v2\.model state dict \(missing 'netcnnaud\.0\.weight'"
    ):
        load_syncnet(path)
    state = SyncNet().state_dict()
    state["netfcaud.3.weight"] = torch.zeros(512, 512)
    torch.save(state, path)
    with pytest.raises(
        MissingResourceError, match=r"'netfcaud\.3\.weight' has shape \(512, 512\), expected \(1024, 512\)"
    ):
        load_syncnet(path)


def test_non_torch_file_is_rejected(tmp_path):
    path = tmp_path / "junk.model"
    path.write_bytes(b"not a pickle at all")
    with pytest.raises(MissingResourceError, match=r"junk\.model: cannot read as a torch state dict"):
        load_syncnet(path)
