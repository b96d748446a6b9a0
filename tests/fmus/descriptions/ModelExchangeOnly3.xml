<?xml version="1.0" encoding="UTF-8"?>
<!-- model_exchange_only.fmu: a valid FMI 3 description that offers only
     Model Exchange (no CoSimulation element), for importer error tests. The
     FMU carries the Dahlquist3 library, whose fmi3InstantiateModelExchange
     returns NULL, and has its own instantiationToken. -->
<fmiModelDescription
  fmiVersion="3.0"
  modelName="ModelExchangeOnly3"
  description="Dahlquist equation offered as Model Exchange only"
  generationTool="mimic tests/fmus (hand-written)"
  instantiationToken="{3334aea9-8390-471a-ac92-4f8756cb6117}">
  <ModelExchange modelIdentifier="Dahlquist3"/>
  <LogCategories>
    <Category name="logEvents" description="Debug messages (sent only with loggingOn)"/>
    <Category name="logStatusWarning" description="Messages that come with fmi3Warning"/>
    <Category name="logStatusError" description="Messages that come with fmi3Error"/>
    <Category name="logStatusFatal" description="Messages that come with fmi3Fatal"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="Simulation time"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="exact" start="1" description="State"/>
    <Float64 name="der(x)" valueReference="4" causality="local" variability="continuous" initial="calculated" derivative="1" description="x' = -k x"/>
    <Float64 name="k" valueReference="2" causality="parameter" variability="fixed" start="1" description="Decay rate"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="1" dependencies="1"/>
    <ContinuousStateDerivative valueReference="4" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="1 2"/>
  </ModelStructure>
</fmiModelDescription>
