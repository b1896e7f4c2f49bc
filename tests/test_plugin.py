"""Plugin lifecycle, provider registration and help."""

import configparser
import os

from conftest import ROOT
from qgis.core import QgsApplication

import directgeo


def registry():
    return QgsApplication.processingRegistry()


def test_metadata_txt():
    meta = configparser.ConfigParser()
    meta.read(os.path.join(ROOT, "metadata.txt"))
    general = meta["general"]
    assert general["name"] == "DirectGeo"
    assert general["qgisMinimumVersion"] == "3.22"
    assert general["hasProcessingProvider"] == "yes"
    assert os.path.exists(os.path.join(ROOT, general["icon"]))


def test_class_factory_without_iface_registers_once_and_unloads(qgis_processing):
    existing = registry().providerById("directgeo")
    if existing is not None:  # the session fixture's provider
        registry().removeProvider(existing)
    plugin = directgeo.classFactory(None)
    plugin.initProcessing()
    provider = registry().providerById("directgeo")
    assert provider is not None
    plugin.initProcessing()  # a second call must not add (and delete) another
    assert registry().providerById("directgeo") is provider
    assert provider.algorithm("photometadata") is not None
    other = directgeo.classFactory(None)
    other.initProcessing()  # another instance leaves the registered one alone
    assert registry().providerById("directgeo") is provider
    assert other.provider is None
    plugin.unload()
    assert registry().providerById("directgeo") is None
    assert plugin.provider is None
    plugin.initProcessing()  # and can register again (re-enable without restart)
    assert registry().providerById("directgeo") is not None
    plugin.unload()


def test_provider_icon_names_and_help(provider):
    assert provider.id() == "directgeo"
    assert provider.name() == "DirectGeo"
    assert not provider.icon().isNull()
    algs = provider.algorithms()
    assert algs
    for alg in algs:
        assert alg.id() == "directgeo:" + alg.name()
        assert not alg.icon().isNull()
        assert alg.shortHelpString()
        assert alg.displayName()
        for param in alg.parameterDefinitions():
            assert param.help(), "%s.%s has no help" % (alg.name(), param.name())
            assert param.name() in alg.shortHelpString()
        clone = alg.createInstance()
        assert type(clone) is type(alg) and clone is not alg
